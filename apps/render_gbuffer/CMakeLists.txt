# render_gbuffer: a mesh's G-buffer as image files (normals PNG, mask, depth EXR, JSON report).
add_executable(render_gbuffer main.cpp)
target_link_libraries(render_gbuffer PRIVATE ss::render ss::mesh CLI11::CLI11 nlohmann_json::nlohmann_json)
ss_warnings(render_gbuffer)
