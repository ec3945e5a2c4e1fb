find_package(Threads REQUIRED)

ss_add_module(NAME synth
  SOURCES src/options.cpp src/synth.cpp
  DEPS ss::core Threads::Threads)
# The vectorised distances must round exactly as the scalar definition: no fused multiply-adds.
target_compile_options(ss_synth PRIVATE -ffp-contract=off)

ss_add_test(synth
  SOURCES test/options_test.cpp test/synth_test.cpp test/quality_test.cpp
  DEPS ss::synth)

ss_add_benchmark(synth synth_bench SOURCES perf/synth_bench.cpp DEPS ss::synth)
