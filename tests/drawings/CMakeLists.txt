# Real drawings' surroundings, paper and inner contours across modules (issue 20): a procedural
# sphere with a cast shadow drawn around it gives a bunny whose band holds no shadow; the
# calibration's reading of a procedural scan against the classification it was drawn with; inner
# contours on two overlapping spheres and the torus knot, none on smooth surfaces.
if(TARGET ss_procedural AND TARGET ss_render AND TARGET ss_mesh AND TARGET ss_calib AND TARGET ss_metrics)
  ss_add_test(drawings SOURCES drawings_test.cpp
    DEPS ss::synth ss::procedural ss::render ss::mesh ss::calib ss::metrics)
endif()
