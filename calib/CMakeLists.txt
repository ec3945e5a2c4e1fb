ss_add_module(NAME calib
  SOURCES src/calibrate.cpp src/surroundings.cpp src/options.cpp src/rank.cpp src/track.cpp src/outline.cpp src/refusals.cpp
          src/reading.cpp src/implied.cpp src/confidence.cpp src/sheet.cpp src/through_sheet.cpp src/overlay.cpp
          src/evidence.cpp src/rectify.cpp src/output.cpp src/detect.cpp src/boundary.cpp src/fit.cpp src/ellipse.cpp
  DEPS ss::core opencv_core opencv_imgproc nlohmann_json::nlohmann_json
  PRIVATE_DEPS Ceres::ceres)

# The seeded generator of synthetic scans and photographs with known ellipses (tests, benchmark).
add_library(ss_calib_sets STATIC sets/synthetic.cpp sets/hard.cpp)
add_library(ss::calib_sets ALIAS ss_calib_sets)
target_include_directories(ss_calib_sets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sets)
target_link_libraries(ss_calib_sets PUBLIC ss::calib ss::core opencv_imgproc opencv_imgcodecs)
ss_warnings(ss_calib_sets)

add_executable(calib_make_set tools/make_set.cpp)
target_link_libraries(calib_make_set PRIVATE ss::calib_sets)
ss_warnings(calib_make_set)

# The whole synthetic sets (existing and hard kinds) against their truth: a table per style and mount.
add_executable(calib_measure_sets tools/measure_sets.cpp)
target_link_libraries(calib_measure_sets PRIVATE ss::calib_sets)
ss_warnings(calib_measure_sets)

ss_add_test(calib
  SOURCES test/synthetic_set_test.cpp test/hard_set_test.cpp
  DEPS ss::calib ss::calib_sets)
if(TARGET calib_test)  # absent when SS_BUILD_TESTS is off (scripts/fuzz.sh)
  target_include_directories(calib_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()

# Unit tests: ellipse maths vs plain formulas, the Ceres fit vs the OpenCV fit, refusals, JSON fields.
ss_add_test(calib NAME calib_unit_test
  SOURCES test/calib_unit_test.cpp
  DEPS ss::calib ss::calib_sets Ceres::ceres nlohmann_json::nlohmann_json)
if(TARGET calib_unit_test)
  target_include_directories(calib_unit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()

# Real drawings vs OpenCV's HoughCircles, against our own annotations (calib/sets/drawn_annotations.json).
add_executable(calib_measure_drawn tools/measure_drawn.cpp)
target_link_libraries(calib_measure_drawn PRIVATE ss::calib ss::core opencv_imgproc)
target_compile_definitions(calib_measure_drawn PRIVATE SS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ss_warnings(calib_measure_drawn)

ss_add_benchmark(calib calib_bench SOURCES perf/calibrate_bench.cpp DEPS ss::calib ss::calib_sets)

# A polar unwrap around a rim with curves and points drawn on it: for annotating and checking by eye.
add_executable(calib_rim_view tools/rim_view.cpp)
target_link_libraries(calib_rim_view PRIVATE ss::calib ss::core opencv_imgproc)
ss_warnings(calib_rim_view)
