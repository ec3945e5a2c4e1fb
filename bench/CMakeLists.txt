# Programs that evaluate the whole pipeline: they sit above every library they use, so that no
# library folder reaches up into the ones built on it.

# beyond_eval: the coherent mode against the lit sphere, the paper preset and the floor on the
# procedural styles (a plain program that prints a table; see modules/synth/README.md).
if(SS_BUILD_BENCHMARKS AND TARGET ss_synth AND TARGET ss_procedural AND TARGET ss_metrics)
  add_executable(beyond_eval beyond_eval.cpp)
  target_link_libraries(beyond_eval PRIVATE ss::synth ss::procedural ss::metrics opencv_imgcodecs)
  # --full: full-flann Image Analogies.
  if(TARGET ss_analogy)
    target_link_libraries(beyond_eval PRIVATE ss::analogy)
    target_compile_definitions(beyond_eval PRIVATE SS_EVAL_ANALOGY=1)
  endif()
  # --mesh: a mesh target rendered by OSMesa.
  if(TARGET ss_mesh AND TARGET ss_render)
    target_link_libraries(beyond_eval PRIVATE ss::mesh ss::render)
    target_compile_definitions(beyond_eval PRIVATE SS_EVAL_MESH=1)
  endif()
  ss_warnings(beyond_eval)
endif()
