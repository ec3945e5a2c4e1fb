# Full-image Image Analogies (FLANN and exact search), the comparison the Style Spheres paper makes.
ss_add_module(NAME analogy
  SOURCES src/analogy.cpp src/options.cpp src/sphere.cpp src/search.cpp src/progress.cpp
          src/deterministic_random_device.cpp
  DEPS ss::core)

# FLANN's KDTreeIndex seeds its point shuffle from std::random_device. Every program that links
# ss_analogy (apps, tests, benchmarks, the Python module) routes libstdc++'s out-of-line
# std::random_device::_M_getval() to src/deterministic_random_device.cpp, which answers from our
# seed while an index is being built and forwards to the real one otherwise.
target_link_options(ss_analogy INTERFACE "LINKER:--wrap=_ZNSt13random_device9_M_getvalEv")

# ss::synth owns the Options/Result types we take and return. Until its library exists, its
# header alone (the types are plain structs; without the library, Options::check() is not called
# and the fields we use are checked here).
if(TARGET ss::synth)
  target_link_libraries(ss_analogy PUBLIC ss::synth)
  target_compile_definitions(ss_analogy PRIVATE SS_ANALOGY_HAVE_SYNTH=1)
else()
  target_include_directories(ss_analogy PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/modules/synth/include>)
endif()

# FLANN's headers warn under -Wpedantic: include them as system headers.
get_target_property(_flann_inc PkgConfig::FLANN INTERFACE_INCLUDE_DIRECTORIES)
if(_flann_inc)
  target_include_directories(ss_analogy SYSTEM PRIVATE ${_flann_inc})
endif()
target_link_libraries(ss_analogy PRIVATE PkgConfig::FLANN)
target_include_directories(ss_analogy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

ss_add_test(analogy
  SOURCES test/analogy_test.cpp test/options_test.cpp test/progress_test.cpp
  DEPS ss::analogy)
if(TARGET analogy_test)
  # The search test reaches the private search header; the fixtures are shared with perf/.
  target_include_directories(analogy_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/test)
  # The control test builds a stock FLANN index outside our seeded scope.
  if(_flann_inc)
    target_include_directories(analogy_test SYSTEM PRIVATE ${_flann_inc})
  endif()
  target_link_libraries(analogy_test PRIVATE PkgConfig::FLANN)
endif()

ss_add_benchmark(analogy analogy_bench SOURCES perf/analogy_bench.cpp DEPS ss::analogy)
