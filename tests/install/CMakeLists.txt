# The install and the Debian packages (cmake/StyleSpheresInstall.cmake, StyleSpheresPackage.cmake),
# checked by install_test.sh from a fresh folder each: CTest names install.<what>.
if(NOT TARGET analogy_render)
  return()
endif()
set(ss_install_apps "")
foreach(app analogy_render sphere_calibrate make_style render_gbuffer ss_imgdiff)
  if(TARGET ${app})
    string(APPEND ss_install_apps "${app} ")
  endif()
endforeach()
set(ss_install_env
  "SS_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "SS_BUILD_DIR=${PROJECT_BINARY_DIR}" "SS_APPS=${ss_install_apps}"
  "SS_ANALOGY_RENDER=$<TARGET_FILE:analogy_render>" "SS_CXX=${CMAKE_CXX_COMPILER}"
  "SS_CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
if(SS_BUILD_PYTHON)
  list(APPEND ss_install_env "SS_PYTHON=${Python_EXECUTABLE}" "SS_PYTHON_SITE=${SS_PYTHON_INSTALL_DIR}")
else()
  list(APPEND ss_install_env "SS_PYTHON=")
endif()

function(ss_install_test name mode)
  add_test(NAME install.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${mode})
  set_tests_properties(install.${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "${ss_install_env};SS_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}")
endfunction()

ss_install_test(BundledStyleByName build-tree)
# An installed sanitizer build is no product (a consumer would need the sanitizer runtime too).
if(NOT SS_SANITIZE AND NOT SS_FUZZ)
  ss_install_test(PrefixServesAConsumerProject prefix)
  find_program(SS_DPKG_DEB dpkg-deb)
  find_program(SS_DPKG_SHLIBDEPS dpkg-shlibdeps)
  if(SS_DPKG_DEB AND SS_DPKG_SHLIBDEPS)
    ss_install_test(DebianPackages package)
  endif()
endif()
