# render_gbuffer: a mesh's G-buffer as image files (normals PNG, mask, depth EXR, JSON report).
# render_gbuffer_cli: the command line as a function (cli.hpp), for the app and its fuzz target.
add_library(render_gbuffer_cli STATIC cli.cpp)
target_include_directories(render_gbuffer_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ss_compile_bound(render_gbuffer_cli)  # CLI11 is header-only: compile-bound, not run-time-bound
target_link_libraries(render_gbuffer_cli PUBLIC ss::render ss::mesh PRIVATE ss_app_cli)
ss_warnings(render_gbuffer_cli)
add_executable(render_gbuffer main.cpp)
target_link_libraries(render_gbuffer PRIVATE render_gbuffer_cli ss::render ss::mesh nlohmann_json::nlohmann_json)
ss_warnings(render_gbuffer)
ss_compile_bound(render_gbuffer)  # a thin app: the work is in the libraries
