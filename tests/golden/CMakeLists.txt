# Same bytes: hashes of the outputs of a fixed set of app runs (both presets, several options, both
# thread settings, mesh and normal-map inputs, full-image analogies, a calibration). A refactor
# must leave every hash as it is; a change that means to alter an output updates its row.
if(TARGET analogy_render AND TARGET sphere_calibrate AND TARGET ss_calib_sets)
  ss_add_test(golden SOURCES golden_test.cpp DEPS ss::core ss::calib_sets nlohmann_json::nlohmann_json)
  if(TARGET golden_test)
    add_dependencies(golden_test analogy_render sphere_calibrate)
    target_compile_definitions(golden_test PRIVATE
      ANALOGY_RENDER="$<TARGET_FILE:analogy_render>" SPHERE_CALIBRATE="$<TARGET_FILE:sphere_calibrate>")
  endif()
endif()
