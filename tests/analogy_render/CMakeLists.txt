# End-to-end tests of apps/analogy_render: run the program on inputs made in the test.
if(TARGET analogy_render)
  ss_add_test(analogy_render SOURCES analogy_render_test.cpp DEPS ss::synth nlohmann_json::nlohmann_json)
  if(TARGET analogy_render_test)
    add_dependencies(analogy_render_test analogy_render)
    target_compile_definitions(analogy_render_test PRIVATE ANALOGY_RENDER="$<TARGET_FILE:analogy_render>")
    if(TARGET ss_render AND TARGET ss_mesh)
      target_compile_definitions(analogy_render_test PRIVATE SS_APP_HAS_MESH=1)
      target_link_libraries(analogy_render_test PRIVATE ss::render ss::mesh)  # RendersAMesh's reference
    endif()
  endif()
endif()
