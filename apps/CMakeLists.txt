# Thin command-line programs, one folder each. A folder joins the build when it has a CMakeLists.txt.
# ss_app_cli: the command-line grammar every app's <app>_cli library shares (include/ss/apps,
# common/): flags, --help, --version, outputs checked before any work.
add_library(ss_app_cli STATIC common/command_line.cpp common/outputs.cpp)
target_include_directories(ss_app_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ss_app_cli PUBLIC ss::core PRIVATE CLI11::CLI11)
target_compile_definitions(ss_app_cli PRIVATE SS_VERSION="${PROJECT_VERSION}")
ss_warnings(ss_app_cli)
ss_compile_bound(ss_app_cli)  # CLI11 is header-only: compile-bound, not run-time-bound

file(GLOB app_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT app_dirs)
foreach(dir ${app_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/(common|include)$")
    add_subdirectory(${dir})
  endif()
endforeach()
