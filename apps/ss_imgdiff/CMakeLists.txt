# ss_imgdiff_cli: the command line as a function (cli.hpp), for the app and its fuzz target.
add_library(ss_imgdiff_cli STATIC cli.cpp)
target_include_directories(ss_imgdiff_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ss_compile_bound(ss_imgdiff_cli)  # CLI11 is header-only: compile-bound, not run-time-bound
target_link_libraries(ss_imgdiff_cli PUBLIC ss::metrics PRIVATE ss_app_cli)
ss_warnings(ss_imgdiff_cli)
add_executable(ss_imgdiff ss_imgdiff.cpp)
target_link_libraries(ss_imgdiff PRIVATE ss_imgdiff_cli ss::metrics)
ss_warnings(ss_imgdiff)
ss_compile_bound(ss_imgdiff)  # a thin app: the work is in the libraries

# The CLI end to end (files in, table/JSON out, exit codes); CTest names metrics.ImgDiff.*.
ss_add_test(metrics NAME ss_imgdiff_test SOURCES ss_imgdiff_test.cpp DEPS ss::metrics)
if(TARGET ss_imgdiff_test)
  add_dependencies(ss_imgdiff_test ss_imgdiff)
  target_compile_definitions(ss_imgdiff_test PRIVATE SS_IMGDIFF="$<TARGET_FILE:ss_imgdiff>")
endif()
