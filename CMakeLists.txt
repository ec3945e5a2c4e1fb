cmake_minimum_required(VERSION 3.25)
project(stylespheres VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the synthesis is a tight inner loop and Debug is 20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)   # the Python module links our static libraries
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SS_BUILD_TESTS      "Build the unit and end-to-end tests" ON)
option(SS_BUILD_BENCHMARKS "Build the google-benchmark programs"  ON)
option(SS_BUILD_PYTHON     "Build the pybind11 module"           ON)
option(SS_WERROR           "Treat warnings in our own code as errors" ON)
option(SS_SANITIZE         "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SS_FUZZ             "Build the libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(StyleSpheresDependencies)
include(StyleSpheresModule)

if(SS_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Libraries in dependency order, then the programs and bindings built on them.
# A folder joins the build as soon as it has a CMakeLists.txt.
foreach(dir
    modules/core modules/procedural modules/mesh modules/motion modules/render modules/metrics modules/video modules/synth modules/analogy modules/sequence
    calib apps tests python bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# cmake --install (what lands where: cmake/StyleSpheresInstall.cmake) and the Debian packages
# (cpack -G DEB: cmake/StyleSpheresPackage.cmake).
include(StyleSpheresInstall)
include(StyleSpheresPackage)
