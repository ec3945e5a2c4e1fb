# The stylespheres Python module for Debian's /usr/bin/python3 (cmake/StyleSpheresDependencies.cmake
# finds it and pybind11). The module lands in <build>/python/, so
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import stylespheres"
# works straight after the build. One binding file per C++ module; a module's file joins when its
# library target exists.
if(NOT SS_BUILD_PYTHON)
  return()
endif()

set(ss_py_sources src/module.cpp src/ndarray.cpp src/options.cpp src/core.cpp src/metrics.cpp)
set(ss_py_libs ss::core ss::metrics)
set(ss_py_defs "")
if(TARGET ss_synth)
  list(APPEND ss_py_sources src/synth.cpp)
  list(APPEND ss_py_libs ss::synth)
  list(APPEND ss_py_defs SS_HAVE_SYNTH)
endif()

if(TARGET ss_synth AND TARGET ss_analogy)
  list(APPEND ss_py_sources src/analogy.cpp)
  list(APPEND ss_py_libs ss::analogy)
  list(APPEND ss_py_defs SS_HAVE_ANALOGY)
endif()

if(TARGET ss_procedural)
  list(APPEND ss_py_sources src/procedural.cpp)
  list(APPEND ss_py_libs ss::procedural)
  list(APPEND ss_py_defs SS_HAVE_PROCEDURAL)
endif()

if(TARGET ss_motion)
  list(APPEND ss_py_sources src/motion.cpp)
  list(APPEND ss_py_libs ss::motion)
  list(APPEND ss_py_defs SS_HAVE_MOTION)
endif()

if(TARGET ss_video)
  list(APPEND ss_py_sources src/video.cpp)
  list(APPEND ss_py_libs ss::video)
  list(APPEND ss_py_defs SS_HAVE_VIDEO)
endif()

if(TARGET ss_render AND TARGET ss_mesh)
  list(APPEND ss_py_sources src/render.cpp src/mesh.cpp src/sequence.cpp)
  list(APPEND ss_py_libs ss::render ss::mesh)
  list(APPEND ss_py_defs SS_HAVE_RENDER)
endif()

if(TARGET ss_sequence AND TARGET ss_video)
  list(APPEND ss_py_sources src/animation.cpp)
  list(APPEND ss_py_libs ss::sequence)
  list(APPEND ss_py_defs SS_HAVE_SEQUENCE)
endif()

if(TARGET ss_calib)
  list(APPEND ss_py_sources src/calib.cpp)
  list(APPEND ss_py_libs ss::calib)
  list(APPEND ss_py_defs SS_HAVE_CALIB)
endif()

pybind11_add_module(stylespheres_python MODULE ${ss_py_sources})
target_link_libraries(stylespheres_python PRIVATE ${ss_py_libs})
target_compile_definitions(stylespheres_python PRIVATE ${ss_py_defs})
set_target_properties(stylespheres_python PROPERTIES
  OUTPUT_NAME stylespheres
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
ss_warnings(stylespheres_python)

# Pure-Python parts beside the module, so that the same PYTHONPATH imports them (and a Dask
# worker started with it).
configure_file(stylespheres_segments.py ${CMAKE_CURRENT_BINARY_DIR}/stylespheres_segments.py COPYONLY)

if(SS_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
            --ignore=${CMAKE_CURRENT_SOURCE_DIR}/tests/test_segments_cluster.py)
  # A local Dask cluster (two worker processes): its own entry, labelled as the tests of external
  # programs are.
  add_test(NAME python.segments_cluster
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_segments_cluster.py)
  # Which optional bindings the tests must find (a missing one fails rather than skips), and the
  # app the parity test runs.
  set(ss_py_expect "")
  set(ss_py_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PYTHONDONTWRITEBYTECODE=1")
  foreach(dep synth analogy procedural render calib motion video sequence)
    if(TARGET ss_${dep})
      string(APPEND ss_py_expect "${dep},")
    endif()
  endforeach()
  list(APPEND ss_py_env "SS_EXPECT_BINDINGS=${ss_py_expect}")
  if(TARGET analogy_render)
    list(APPEND ss_py_env "SS_EXPECT_APPS=analogy_render," "SS_ANALOGY_RENDER=$<TARGET_FILE:analogy_render>")
  endif()
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${ss_py_env}" TIMEOUT 600)
  set_tests_properties(python.segments_cluster PROPERTIES ENVIRONMENT "${ss_py_env}" TIMEOUT 120 LABELS no_sanitizer)
endif()

# The Blender add-on: its zip, and its test when the build has tests.
add_subdirectory(blender)
