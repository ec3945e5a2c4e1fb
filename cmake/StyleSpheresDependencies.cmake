# The real components, each through its own CMake config or pkg-config file.
# scripts/setup.sh installs every one of them from Debian.

find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Ceres 2.1 REQUIRED)

find_package(PkgConfig REQUIRED)
pkg_check_modules(FLANN REQUIRED IMPORTED_TARGET flann>=1.9)
# osmesa.pc carries the OSMesa API version (8.0 for Mesa 22); Mesa's own version comes from dri.pc.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa>=8)

# OpenMesh's config (Debian's libopenmesh-dev, version 9) has no version file: targets
# OpenMeshCore and OpenMeshTools.
find_package(OpenMesh REQUIRED CONFIG)
# assimp (Debian's libassimp-dev, 5.2) reads glTF 2.0, FBX and COLLADA beside OpenMesh's formats.
find_package(assimp 5.2 REQUIRED CONFIG)

if(SS_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
endif()
if(SS_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
endif()
if(SS_BUILD_PYTHON)
  # Debian's interpreter, whatever python3 comes first on PATH (pyenv, venvs).
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the bindings and pytest")
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()
