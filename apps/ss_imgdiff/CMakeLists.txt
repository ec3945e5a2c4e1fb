add_executable(ss_imgdiff ss_imgdiff.cpp)
target_link_libraries(ss_imgdiff PRIVATE ss::metrics CLI11::CLI11)
ss_warnings(ss_imgdiff)

# The CLI end to end (files in, table/JSON out, exit codes); CTest names metrics.ImgDiff.*.
ss_add_test(metrics NAME ss_imgdiff_test SOURCES ss_imgdiff_test.cpp DEPS ss::metrics)
if(TARGET ss_imgdiff_test)
  add_dependencies(ss_imgdiff_test ss_imgdiff)
  target_compile_definitions(ss_imgdiff_test PRIVATE SS_IMGDIFF="$<TARGET_FILE:ss_imgdiff>")
endif()
