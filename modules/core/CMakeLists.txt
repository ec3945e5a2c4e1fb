ss_add_module(NAME core
  SOURCES src/atlas.cpp src/surroundings.cpp src/data_paths.cpp src/fields.cpp src/file_io.cpp src/gbuffer.cpp src/inner_band.cpp src/image.cpp src/image_io.cpp src/lit_sphere.cpp src/rng.cpp
  DEPS opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)

ss_add_test(core
  SOURCES test/atlas_test.cpp test/surroundings_test.cpp test/inner_band_test.cpp test/bilinear_test.cpp test/check_test.cpp test/data_paths_test.cpp test/fields_test.cpp test/gbuffer_test.cpp test/image_io_test.cpp
          test/image_test.cpp test/lit_sphere_test.cpp test/rng_test.cpp test/file_io_test.cpp test/round_test.cpp
  DEPS ss::core)
