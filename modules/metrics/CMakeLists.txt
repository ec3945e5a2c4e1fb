ss_add_module(NAME metrics
  SOURCES src/compare.cpp src/fidelity.cpp src/patch_distance.cpp src/region.cpp src/source_map.cpp
          src/texture.cpp src/tone.cpp
  DEPS ss::core opencv_core opencv_imgproc)

ss_add_test(metrics
  SOURCES test/compare_test.cpp test/fidelity_test.cpp test/patch_distance_test.cpp
          test/source_map_test.cpp test/texture_test.cpp test/tone_test.cpp
  DEPS ss::metrics)
