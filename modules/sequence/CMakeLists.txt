# Sequences: frames rendered in order through one renderer and drawn by the temporal synthesis
# (analogy_render --frames, ss.render_sequence). Needs the renderer.
if(NOT TARGET ss_render OR NOT TARGET ss_synth OR NOT TARGET ss_mesh)
  return()
endif()

ss_add_module(NAME sequence
  SOURCES src/sequence.cpp src/frame_sources.cpp src/warping_error.cpp
  DEPS ss::render ss::synth ss::mesh ss::motion)

ss_add_test(sequence
  SOURCES test/sequence_test.cpp
  DEPS ss::sequence)
# The temporal mode's warping error must be below this share of independent frames' (a little above
# what it reaches on the test's turntable, 0.26).
if(TARGET sequence_test)
  target_compile_definitions(sequence_test PRIVATE SS_TEMPORAL_SHARE=0.29)
endif()
