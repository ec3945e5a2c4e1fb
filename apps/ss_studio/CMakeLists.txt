# ss_studio: the web studio. ss_studio_lib holds the server, the sessions and their rendering (one
# idea a file, see README.md), for the app and its tests; web/ is the page, served from
# <build>/apps/ss_studio/web (a link to the source's) or, installed, share/stylespheres/studio.
# It needs every library and cpp-httplib; without them it is not built.
pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
if(NOT HTTPLIB_FOUND OR NOT TARGET ss_render OR NOT TARGET ss_mesh OR NOT TARGET ss_calib OR NOT TARGET ss_analogy
   OR NOT TARGET ss_sequence OR NOT TARGET ss_video)
  message(STATUS "ss_studio: not built (needs cpp-httplib, scripts/setup.sh installs libcpp-httplib-dev)")
  return()
endif()

add_library(ss_studio_lib STATIC catalog.cpp drawing.cpp server.cpp session.cpp session_table.cpp settings.cpp
  static_files.cpp turntable.cpp)
target_include_directories(ss_studio_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# opencv_imgcodecs: the previews' PNGs (ss_core no longer links it).
target_link_libraries(ss_studio_lib PUBLIC ss::sequence ss::video ss::synth ss::analogy ss::render ss::mesh ss::calib
  ss::core ss_app_cli nlohmann_json::nlohmann_json opencv_imgcodecs PRIVATE PkgConfig::HTTPLIB)
ss_warnings(ss_studio_lib)

add_library(ss_studio_cli STATIC cli.cpp)
target_include_directories(ss_studio_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ss_studio_cli PUBLIC ss::core PRIVATE ss_app_cli)
ss_warnings(ss_studio_cli)
ss_compile_bound(ss_studio_cli)  # CLI11 is header-only: compile-bound, not run-time-bound

add_executable(ss_studio main.cpp)
target_link_libraries(ss_studio PRIVATE ss_studio_lib ss_studio_cli)
ss_warnings(ss_studio)
ss_compile_bound(ss_studio)

file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/web ${CMAKE_CURRENT_BINARY_DIR}/web SYMBOLIC)
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stylespheres/studio COMPONENT runtime)
