# End-to-end tests of apps/analogy_render: run the program on inputs made in the test (inputs.hpp).
#   analogy_render_test.cpp  renders against the library, presets, threads, styles, exit codes
#   flags_test.cpp           every registry field a flag under both spellings; help, version, messages
#   batch_test.cpp           batches: the single calls' bytes, the manifest, colliding patterns
#   camera_matrix_test.cpp   --camera-matrix: a framed camera as matrices, a shifted one, refusals
#   sequence_test.cpp        sequences: a turntable in one call, its video, a mesh sequence, the refusals
if(TARGET analogy_render)
  set(ss_ar_deps ss::synth nlohmann_json::nlohmann_json opencv_imgcodecs)  # imgcodecs: cv::imread of the outputs
  foreach(dep render mesh analogy)
    if(TARGET ss_${dep})
      list(APPEND ss_ar_deps ss::${dep})
    endif()
  endforeach()
  ss_add_test(analogy_render SOURCES analogy_render_test.cpp flags_test.cpp batch_test.cpp camera_matrix_test.cpp sequence_test.cpp DEPS ${ss_ar_deps})
  if(TARGET analogy_render_test)
    add_dependencies(analogy_render_test analogy_render)
    target_compile_definitions(analogy_render_test PRIVATE ANALOGY_RENDER="$<TARGET_FILE:analogy_render>"
                               SS_PROJECT_VERSION="${PROJECT_VERSION}")
    if(TARGET ss_render AND TARGET ss_mesh)
      target_compile_definitions(analogy_render_test PRIVATE SS_APP_HAS_MESH=1)
      target_link_libraries(analogy_render_test PRIVATE ss::render ss::mesh)
    endif()
    if(TARGET ss_analogy)
      target_compile_definitions(analogy_render_test PRIVATE SS_APP_HAS_ANALOGY=1)
    endif()
    if(TARGET ss_video AND NOT SS_SANITIZE)  # libx264's assembly and threads: the Release stage only, as ss_video's tests
      target_compile_definitions(analogy_render_test PRIVATE SS_APP_HAS_VIDEO=1)
      target_link_libraries(analogy_render_test PRIVATE ss::video)
    endif()
  endif()
endif()
