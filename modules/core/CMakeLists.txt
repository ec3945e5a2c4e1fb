# No opencv_imgcodecs: PNG and JPEG go through libpng and libjpeg, EXR and BMP through imgcodecs
# loaded at their first use (src/codecs.hpp; dlopen).
ss_add_module(NAME core
  SOURCES src/atlas.cpp src/data_paths.cpp src/fields.cpp src/file_io.cpp src/frame_pattern.cpp src/gbuffer.cpp src/image.cpp
          src/image_io.cpp src/inner_band.cpp src/jpeg_codec.cpp src/rim_ink.cpp src/lit_sphere.cpp src/opencv_codecs.cpp src/png_codec.cpp
          src/png_fast.cpp src/png_fast_decode.cpp src/progress_bar.cpp src/rng.cpp src/surroundings.cpp
  DEPS opencv_core opencv_imgproc nlohmann_json::nlohmann_json PkgConfig::PNG PkgConfig::JPEG PkgConfig::ZLIB PkgConfig::DEFLATE ${CMAKE_DL_LIBS})

# imgcodecs: the codecs test holds ours to it, and image_io_test writes files with it.
ss_add_test(core
  SOURCES test/atlas_test.cpp test/bilinear_test.cpp test/check_test.cpp test/codecs_test.cpp test/data_paths_test.cpp
          test/fields_test.cpp test/file_io_test.cpp test/frame_pattern_test.cpp test/gbuffer_test.cpp test/image_io_test.cpp
          test/image_test.cpp test/inner_band_test.cpp test/lit_sphere_test.cpp test/progress_bar_test.cpp test/rng_test.cpp
          test/rim_ink_test.cpp test/round_test.cpp test/surroundings_test.cpp
  DEPS ss::core opencv_imgcodecs)

# io_bench: the load and write stages of a normal-map render (codecs.hpp's two PNG settings).
ss_add_benchmark(core io_bench SOURCES perf/io_bench.cpp DEPS ss::core)
if(TARGET io_bench)
  target_include_directories(io_bench PRIVATE src)
endif()
