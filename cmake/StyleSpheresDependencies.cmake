# The real components, each through its own CMake config or pkg-config file.
# scripts/setup.sh installs every one of them from Debian.

# The libraries' own (shared with the installed package's config). Each records the config or .pc
# file it was found through (SS_LIBRARY_DEPENDENCY_FILES): the Debian packages that own them are
# the -dev package's Depends (cmake/StyleSpheresPackage.cmake).
macro(ss_dependency name)
  find_package(${name} ${ARGN} REQUIRED)
  if(${name}_CONFIG)
    set_property(GLOBAL APPEND PROPERTY SS_LIBRARY_DEPENDENCY_FILES ${${name}_CONFIG})
  endif()
endmacro()
find_package(PkgConfig REQUIRED)
set_property(GLOBAL APPEND PROPERTY SS_LIBRARY_DEPENDENCY_FILES ${PKG_CONFIG_EXECUTABLE})
macro(ss_pkg_dependency prefix spec)
  pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${spec})
  pkg_get_variable(ss_pc_dir ${${prefix}_MODULE_NAME} pcfiledir)
  set_property(GLOBAL APPEND PROPERTY SS_LIBRARY_DEPENDENCY_FILES ${ss_pc_dir}/${${prefix}_MODULE_NAME}.pc)
endmacro()
include(${CMAKE_CURRENT_LIST_DIR}/StyleSpheresLibraryDependencies.cmake)

# The apps', the tests' and the bindings'.
find_package(CLI11 2.1 REQUIRED)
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
  # Where the module installs under the prefix: where Debian's python3 looks for a system package's
  # modules (lib/python3/dist-packages), or the interpreter's own scheme elsewhere.
  execute_process(COMMAND ${Python_EXECUTABLE} -c
    "import sysconfig as s; n = 'deb_system' if 'deb_system' in s.get_scheme_names() else s.get_default_scheme(); print(s.get_path('platlib', n, vars={'platbase': '/P', 'base': '/P'})[3:])"
    OUTPUT_VARIABLE ss_python_site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(SS_PYTHON_INSTALL_DIR ${ss_python_site} CACHE STRING "Where the Python module installs, under the prefix")
endif()
