# End to end: the bundled meshes through render_gbuffer and back through ss::load_gbuffer.
ss_add_test(render NAME render_e2e_test SOURCES render_e2e_test.cpp DEPS ss::render ss::mesh nlohmann_json::nlohmann_json
            opencv_imgcodecs)  # it reads the outputs with cv::imread
if(TARGET render_e2e_test)  # ss_add_test makes nothing when SS_BUILD_TESTS is off (the fuzz build)
  target_compile_definitions(render_e2e_test PRIVATE RENDER_GBUFFER="$<TARGET_FILE:render_gbuffer>")
  add_dependencies(render_e2e_test render_gbuffer)
endif()
