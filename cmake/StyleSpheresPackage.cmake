# cpack -G DEB in the build folder (scripts/package.sh): one Debian package per install component.
#   stylespheres      runtime: the apps, the Python module, the bundled data, man pages and docs.
#                     Depends: what dpkg-shlibdeps finds the binaries link, and the interpreter
#                     (and numpy) the module was built for.
#   stylespheres-dev  dev: headers, static libraries, CMake and pkg-config files. Depends: the -dev
#                     packages that own the config and .pc files this build found its library
#                     dependencies through (the consumer's find_dependency finds the same files).
set(CPACK_PACKAGE_NAME stylespheres)
set(CPACK_PACKAGE_VENDOR "the stylespheres contributors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "render 3D models in the style of a drawing of a sphere (Style Spheres)")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)  # the apps and the Python module; CMake leaves static archives alone
set(CPACK_GENERATOR DEB)

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>-<release>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "the stylespheres contributors")
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)  # stylespheres-dev depends on stylespheres (= version)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME stylespheres)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
if(TARGET stylespheres_python)
  # The module's ABI tag names one interpreter; pybind11's arrays import numpy when used.
  math(EXPR ss_python_next "${Python_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS
    "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${ss_python_next}), python3-numpy")
endif()

set(CPACK_DEBIAN_DEV_PACKAGE_NAME stylespheres-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
find_program(SS_DPKG_QUERY dpkg-query)
if(SS_DPKG_QUERY)
  get_property(ss_library_files GLOBAL PROPERTY SS_LIBRARY_DEPENDENCY_FILES)
  execute_process(COMMAND dpkg-query --search ${ss_library_files}
    OUTPUT_VARIABLE owners RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0)
    string(REGEX REPLACE "(:[a-z0-9]+)?: [^\n]*\n" ";" owners "${owners}")
    list(FILTER owners EXCLUDE REGEX "^$")
    list(REMOVE_DUPLICATES owners)
    list(SORT owners)
    list(JOIN owners ", " CPACK_DEBIAN_DEV_PACKAGE_DEPENDS)
  else()
    message(STATUS "stylespheres-dev: a dependency's config file is not from a Debian package; no Depends")
  endif()
endif()

include(CPack)
cpack_add_component(runtime DISPLAY_NAME "apps, Python module, bundled data"
  DESCRIPTION "The command-line apps (analogy_render, sphere_calibrate, make_style, render_gbuffer, ss_imgdiff), the studio (ss_studio and its page in /usr/share/stylespheres/studio), the stylespheres module for python3, and the bundled styles and meshes in /usr/share/stylespheres.")
cpack_add_component(dev DISPLAY_NAME "headers, static libraries, CMake package" DEPENDS runtime
  DESCRIPTION "Headers and static libraries of the stylespheres modules, for find_package(stylespheres) (targets stylespheres::core, ::synth, ::calib and the others) or pkg-config.")
