find_package(Threads REQUIRED)

ss_add_module(NAME synth
  SOURCES src/options.cpp src/synth.cpp src/sweep_setup.cpp src/targeted.cpp src/progress.cpp src/wavefront.cpp src/band_schedule.cpp src/coherent.cpp src/coherent_atlas.cpp
          src/coherent_neighbourhood.cpp src/shift_speed.cpp src/simd.cpp
          src/coherent_kernels.dispatch.cpp src/matcher_kernels.dispatch.cpp src/edge_distance.cpp src/tone_box.cpp
          src/temporal.cpp src/clean_angles.cpp src/compose.cpp
  DEPS ss::core ss::motion Threads::Threads)
# The vector kernels (src/*.simd.hpp) must round exactly as the scalar definitions, and so must the
# sweeps around them: no fused multiply-adds anywhere in the module.
target_compile_options(ss_synth PRIVATE -ffp-contract=off)
# GCC 12 with the sanitizers reports a false -Wmaybe-uninitialized inside its own AVX-512 headers
# (_mm512_undefined_ps is a self-initialised `__m512 __Y = __Y`, inlined into our kernels).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND SS_SANITIZE)
  set_source_files_properties(src/matcher_kernels.dispatch.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

ss_add_test(synth
  SOURCES test/options_test.cpp test/synth_test.cpp test/quality_test.cpp test/speed_test.cpp test/coherent_test.cpp
          test/coherent_band_test.cpp test/coherent_threads_test.cpp test/edge_distance_test.cpp test/tone_box_test.cpp
          test/surroundings_test.cpp test/compose_test.cpp test/atlas_tables_test.cpp test/window_centre_test.cpp
  DEPS ss::synth ss::metrics)  # metrics: the quality test's tone error and patch distance
# The reference sweeps in the tests are compared byte for byte with the library: the same rule.
if(TARGET synth_test)
  target_compile_options(synth_test PRIVATE -ffp-contract=off)
endif()

# The schedules' threads wait on each other, so a thread that stops without releasing its waiters
# hangs the call: their tests have a time limit.
ss_add_test(synth NAME synth_schedule_test SOURCES test/wavefront_test.cpp test/band_schedule_test.cpp DEPS ss::synth
            TIMEOUT 120)

if(TARGET ss_procedural AND TARGET ss_metrics)
  ss_add_test(synth NAME synth_beyond_test SOURCES test/beyond_test.cpp DEPS ss::synth ss::procedural ss::metrics)
endif()

ss_add_benchmark(synth synth_bench SOURCES perf/synth_bench.cpp DEPS ss::synth)
