# End-to-end tests of apps/sphere_calibrate: run the program on scans made in the test.
if(TARGET sphere_calibrate AND TARGET ss_calib_sets)
  ss_add_test(sphere_calibrate SOURCES sphere_calibrate_test.cpp DEPS ss::calib_sets nlohmann_json::nlohmann_json)
  if(TARGET sphere_calibrate_test)
    add_dependencies(sphere_calibrate_test sphere_calibrate)
    target_compile_definitions(sphere_calibrate_test PRIVATE SPHERE_CALIBRATE="$<TARGET_FILE:sphere_calibrate>"
                               SS_PROJECT_VERSION="${PROJECT_VERSION}")
  endif()
endif()
