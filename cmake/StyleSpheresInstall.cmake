# cmake --install <build> --prefix P: what lands where.
#   bin/                                   the apps (apps/<app>/)
#   libexec/stylespheres/                  analogy_render_full, which analogy_render runs for meshes
#   include/ss/<module>/, lib/libss_*.a    the libraries (ss_add_module) and their public headers
#   lib/cmake/stylespheres/                the package: find_package(stylespheres), stylespheres::<module>
#   lib/pkgconfig/stylespheres.pc          the same for pkg-config
#   <SS_PYTHON_INSTALL_DIR>/               the Python module (lib/python3/dist-packages: Debian's)
#   share/stylespheres/{styles,meshes}/    the bundled data (found by ss/core/data_paths.hpp)
#   share/man/man1/, share/doc/stylespheres/  the apps' --help as man pages, the READMEs
# Two components, which the Debian packages follow (cmake/StyleSpheresPackage.cmake): runtime (apps,
# Python module, data, their docs) and dev (headers, libraries, CMake and pkg-config files).
#
# The libraries stay static, as the build makes them: one build serves the tests, the apps and the
# Python module; the installed apps and module need no libss*.so (nor an ABI promise for one); a
# consumer links them like any static library, its link line carrying their private dependencies,
# which the package's config finds (find_dependency, cmake/StyleSpheresLibraryDependencies.cmake).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/stylespheres)
set(SS_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/stylespheres)
set(SS_INSTALL_DOCDIR ${CMAKE_INSTALL_DATADIR}/doc/stylespheres)

# The build tree looks like an install to ss::bundled_data_dir(): <build>/share/stylespheres is
# the source's data/, the nearest such folder above every program built here.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/data ${PROJECT_BINARY_DIR}/share/stylespheres SYMBOLIC)

# Libraries, headers, the exported targets.
get_property(ss_modules GLOBAL PROPERTY SS_MODULES)
foreach(module ${ss_modules})
  install(TARGETS ss_${module} EXPORT stylespheresTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  get_target_property(module_dir ss_${module} SOURCE_DIR)
  install(DIRECTORY ${module_dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
  if(EXISTS ${module_dir}/README.md)
    file(RELATIVE_PATH module_rel ${PROJECT_SOURCE_DIR} ${module_dir})
    install(FILES ${module_dir}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/stylespheres-dev/${module_rel}
      COMPONENT dev)
  endif()
endforeach()
install(EXPORT stylespheresTargets NAMESPACE stylespheres:: DESTINATION ${SS_INSTALL_CMAKEDIR} COMPONENT dev)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/stylespheresConfig.cmake.in
  ${PROJECT_BINARY_DIR}/stylespheresConfig.cmake
  INSTALL_DESTINATION ${SS_INSTALL_CMAKEDIR} PATH_VARS SS_INSTALL_DATADIR)
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stylespheresConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stylespheresConfig.cmake ${PROJECT_BINARY_DIR}/stylespheresConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/StyleSpheresLibraryDependencies.cmake
  DESTINATION ${SS_INSTALL_CMAKEDIR} COMPONENT dev)

# pkg-config: the modules dependents first (static link order), then the dependencies' libraries
# (cmake/StyleSpheresLibraryDependencies.cmake as linker flags; libopencv_* and the others come
# from Debian's -dev packages), then each module's interface link options.
set(SS_PC_LIBS "")
set(ss_modules_reversed ${ss_modules})
list(REVERSE ss_modules_reversed)
foreach(module ${ss_modules_reversed})
  string(APPEND SS_PC_LIBS " -lss_${module}")
  get_target_property(options ss_${module} INTERFACE_LINK_OPTIONS)
  if(NOT options)
    continue()
  endif()
  foreach(option ${options})
    string(REPLACE "LINKER:" "-Wl," option "${option}")
    string(APPEND SS_PC_DEPENDENCY_OPTIONS " ${option}")
  endforeach()
endforeach()
string(STRIP "${SS_PC_LIBS}" SS_PC_LIBS)
set(SS_PC_DEPENDENCY_LIBS
  "-lceres -lglog -lOpenMeshCore -lassimp -llz4 -lOSMesa -lopencv_videoio -lopencv_imgproc -lopencv_core -lpng16 -ljpeg -lz -ldeflate -ldl -pthread${SS_PC_DEPENDENCY_OPTIONS}")
file(RELATIVE_PATH SS_PC_PREFIX_FROM_PCDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" SS_PC_PREFIX_FROM_PCDIR "${SS_PC_PREFIX_FROM_PCDIR}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/stylespheres.pc.in ${PROJECT_BINARY_DIR}/stylespheres.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/stylespheres.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)

# The apps: apps/<app>/ builds the executable <app> (beside it, its tests).
set(ss_apps "")
get_property(app_dirs DIRECTORY ${PROJECT_SOURCE_DIR}/apps PROPERTY SUBDIRECTORIES)
foreach(dir ${app_dirs})
  get_filename_component(app ${dir} NAME)
  if(TARGET ${app})
    list(APPEND ss_apps ${app})
  endif()
endforeach()
if(ss_apps)
  install(TARGETS ${ss_apps} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()
# What analogy_render hands meshes, calibrations and full-image analogies to (apps/analogy_render).
if(TARGET analogy_render_full)
  install(TARGETS analogy_render_full RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/stylespheres COMPONENT runtime)
endif()

# Man pages from each app's --help (help2man), where running the apps at build time is safe.
find_program(SS_HELP2MAN help2man)
if(ss_apps AND SS_HELP2MAN AND NOT SS_SANITIZE AND NOT SS_FUZZ)
  set(man_pages "")
  foreach(app ${ss_apps})
    set(page ${PROJECT_BINARY_DIR}/man/${app}.1.gz)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${SS_HELP2MAN} -DAPP=$<TARGET_FILE:${app}>
              -DVERSION=${PROJECT_VERSION} -DOUT=${page} -P ${CMAKE_CURRENT_LIST_DIR}/StyleSpheresManPage.cmake
      DEPENDS ${app} ${CMAKE_CURRENT_LIST_DIR}/StyleSpheresManPage.cmake ${CMAKE_CURRENT_LIST_DIR}/stylespheres.h2m
      COMMENT "man page for ${app}" VERBATIM)
    list(APPEND man_pages ${page})
  endforeach()
  add_custom_target(ss_man_pages ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
elseif(ss_apps AND NOT SS_SANITIZE AND NOT SS_FUZZ)
  message(STATUS "help2man not found: no man pages (scripts/setup.sh installs it)")
endif()

# The Python module (SS_PYTHON_INSTALL_DIR: cmake/StyleSpheresDependencies.cmake).
if(TARGET stylespheres_python)
  install(TARGETS stylespheres_python LIBRARY DESTINATION ${SS_PYTHON_INSTALL_DIR} COMPONENT runtime)
  install(FILES ${PROJECT_SOURCE_DIR}/python/stylespheres_segments.py DESTINATION ${SS_PYTHON_INSTALL_DIR} COMPONENT runtime)
endif()

# The bundled data and the docs (licence and provenance with them).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/styles ${PROJECT_SOURCE_DIR}/data/meshes
  DESTINATION ${SS_INSTALL_DATADIR} COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/data/README.md DESTINATION ${SS_INSTALL_DATADIR} COMPONENT runtime)
foreach(readme README.md apps/README.md apps/analogy_render/README.md python/README.md)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${readme})
    get_filename_component(folder ${readme} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${readme} DESTINATION ${SS_INSTALL_DOCDIR}/${folder} COMPONENT runtime)
  endif()
endforeach()
# Debian's place for the licence: <doc>/<package>/copyright.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${SS_INSTALL_DOCDIR} RENAME copyright COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/stylespheres-dev
  RENAME copyright COMPONENT dev)
