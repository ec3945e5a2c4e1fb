ss_add_module(NAME render
  SOURCES src/camera.cpp src/renderer.cpp
  DEPS ss::core ss::mesh Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::OSMESA)

ss_add_test(render
  SOURCES test/camera_test.cpp test/renderer_test.cpp
  DEPS ss::render)

ss_add_benchmark(render render_bench SOURCES perf/render_bench.cpp DEPS ss::render)
