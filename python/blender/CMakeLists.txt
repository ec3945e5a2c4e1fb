# The Blender add-on (python/blender/README.md): the zip Blender's preferences install, and the test
# that Blender runs on it (tests/addon_test.py: it registers the add-on, renders a scene from three
# cameras and checks the masks against Cycles and the pixels against analogy_render).
file(GLOB ss_addon_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stylespheres_blender/*.py)
set(ss_addon_zip ${CMAKE_CURRENT_BINARY_DIR}/stylespheres_blender.zip)
add_custom_command(OUTPUT ${ss_addon_zip}
  COMMAND ${CMAKE_COMMAND} -E tar cf ${ss_addon_zip} --format=zip ${ss_addon_files}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${ss_addon_files}
  COMMENT "The Blender add-on as a zip for Preferences > Add-ons > Install")
add_custom_target(stylespheres_blender_zip ALL DEPENDS ${ss_addon_zip})

# scripts/setup.sh installs blender, so a machine without it fails this test instead of skipping it;
# -DSS_BLENDER_TEST=OFF leaves the test out of a build on purpose.
option(SS_BLENDER_TEST "Test the Blender add-on (needs blender: scripts/setup.sh installs it)" ON)
if(NOT SS_BUILD_TESTS OR NOT SS_BLENDER_TEST OR NOT TARGET analogy_render)
  return()
endif()
find_program(SS_BLENDER blender)
set(ss_addon_test_out ${CMAKE_CURRENT_BINARY_DIR}/addon_test)
if(SS_BLENDER)
  add_test(NAME blender.addon
    COMMAND ${SS_BLENDER} -b --factory-startup --python-exit-code 1 --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/addon_test.py
            -- --addon-zip ${ss_addon_zip} --module-folder ${PROJECT_BINARY_DIR}/python
               --analogy-render $<TARGET_FILE:analogy_render> --out ${ss_addon_test_out})
else()
  add_test(NAME blender.addon COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/no_blender.cmake)
endif()
# The animation (tests/animation_test.py): a frame range in the temporal mode, its MP4, the warping
# error against independent frames, a change of triangles.
set(ss_animation_test_out ${CMAKE_CURRENT_BINARY_DIR}/animation_test)
if(SS_BLENDER)
  add_test(NAME blender.animation
    COMMAND ${SS_BLENDER} -b --factory-startup --python-exit-code 1 --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/animation_test.py
            -- --addon-zip ${ss_addon_zip} --module-folder ${PROJECT_BINARY_DIR}/python --out ${ss_animation_test_out})
else()
  add_test(NAME blender.animation COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/no_blender.cmake)
endif()
# Blender's user folders inside the test's own, so that the install reaches no one's settings.
set_tests_properties(blender.addon PROPERTIES LABELS no_sanitizer TIMEOUT 300
  ENVIRONMENT "BLENDER_USER_SCRIPTS=${ss_addon_test_out}/user/scripts;BLENDER_USER_CONFIG=${ss_addon_test_out}/user/config")
set_tests_properties(blender.animation PROPERTIES LABELS no_sanitizer TIMEOUT 300
  ENVIRONMENT "BLENDER_USER_SCRIPTS=${ss_animation_test_out}/user/scripts;BLENDER_USER_CONFIG=${ss_animation_test_out}/user/config")
