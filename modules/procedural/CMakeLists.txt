ss_add_module(NAME procedural
  SOURCES src/draw.cpp src/options.cpp src/sphere.cpp src/surroundings.cpp src/target.cpp
  DEPS ss::core)

ss_add_test(procedural
  SOURCES test/style_test.cpp test/target_test.cpp
  DEPS ss::procedural)

ss_add_benchmark(procedural procedural_bench SOURCES perf/draw_bench.cpp DEPS ss::procedural)
