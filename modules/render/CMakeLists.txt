ss_add_module(NAME render
  SOURCES src/camera.cpp src/camera_matrices.cpp src/camera_path.cpp src/motion.cpp src/renderer.cpp src/surface.cpp
  DEPS ss::core ss::mesh ss::motion Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::OSMESA nlohmann_json::nlohmann_json)

ss_add_test(render
  SOURCES test/camera_test.cpp test/camera_matrices_test.cpp test/camera_path_test.cpp test/motion_test.cpp test/renderer_test.cpp test/renderer_threads_test.cpp test/surface_test.cpp
  DEPS ss::render)

ss_add_benchmark(render render_bench SOURCES perf/render_bench.cpp DEPS ss::render)
