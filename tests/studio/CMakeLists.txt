# The studio (apps/ss_studio): its settings JSON against the registries (studio.StudioSettings.*),
# its HTTP API's promises (studio.http), a real browser driving the page (studio.browser: Debian's
# headless chromium, chromium-driver and python3-selenium) and the load test (studio.load: 8
# sessions orbiting for 60 s, no failed request, memory bounded). The Python tests drive external
# programs, so the sanitizer stage skips them (label no_sanitizer).
if(NOT TARGET ss_studio)
  return()
endif()
ss_add_test(studio NAME studio_settings_test SOURCES settings_test.cpp DEPS ss_studio_lib)

find_program(SS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SS_PYTHON3 OR NOT SS_BUILD_TESTS)
  return()
endif()
set(studio_tests ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME studio.http COMMAND ${SS_PYTHON3} ${studio_tests}/http_test.py $<TARGET_FILE:ss_studio> ${PROJECT_SOURCE_DIR})
add_test(NAME studio.load
  COMMAND ${SS_PYTHON3} ${studio_tests}/load_test.py $<TARGET_FILE:ss_studio> --sessions 8 --seconds 60)
set_tests_properties(studio.http studio.load PROPERTIES LABELS no_sanitizer ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
if(TARGET analogy_render)
  add_test(NAME studio.browser
    COMMAND ${SS_PYTHON3} ${studio_tests}/browser_test.py $<TARGET_FILE:ss_studio> $<TARGET_FILE:analogy_render>
            ${PROJECT_SOURCE_DIR} --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
  # The turntable's MP4 is decoded by the stylespheres module (ss.read_video).
  set_tests_properties(studio.browser PROPERTIES LABELS no_sanitizer TIMEOUT 600
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
