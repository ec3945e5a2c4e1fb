# End-to-end tests of apps/analogy_render: run the program on inputs made in the test.
if(TARGET analogy_render)
  ss_add_test(analogy_render SOURCES analogy_render_test.cpp DEPS ss::synth nlohmann_json::nlohmann_json)
  if(TARGET analogy_render_test)
    add_dependencies(analogy_render_test analogy_render)
    target_compile_definitions(analogy_render_test PRIVATE ANALOGY_RENDER="$<TARGET_FILE:analogy_render>")
  endif()
endif()
