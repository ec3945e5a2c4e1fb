# Thin command-line programs, one folder each. A folder joins the build when it has a CMakeLists.txt.
# ss_app_cli: the command-line parsing every app's <app>_cli library shares (include/ss/apps).
add_library(ss_app_cli INTERFACE)
target_include_directories(ss_app_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ss_app_cli INTERFACE CLI11::CLI11 ss::core)

file(GLOB app_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT app_dirs)
foreach(dir ${app_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
