# Motion fields between frames: the backward warp, a colour coding, EXR files. Core only, so that
# the synthesis and the metrics can use it without the renderer (which makes the fields).
ss_add_module(NAME motion
  SOURCES src/flow_colour.cpp src/motion_field.cpp src/warp.cpp
  DEPS ss::core)

ss_add_test(motion
  SOURCES test/motion_test.cpp
  DEPS ss::motion)

# Writes the colour picture of a motion EXR (render_gbuffer --motion-next, analogy_render --dump).
add_executable(motion_colour tools/motion_colour.cpp)
target_link_libraries(motion_colour PRIVATE ss::motion)
ss_warnings(motion_colour)
