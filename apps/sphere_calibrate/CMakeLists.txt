# sphere_calibrate_cli: the command line as a function (cli.hpp), for the app and its fuzz target.
add_library(sphere_calibrate_cli STATIC cli.cpp)
target_include_directories(sphere_calibrate_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ss_compile_bound(sphere_calibrate_cli)  # CLI11 is header-only: compile-bound, not run-time-bound
target_link_libraries(sphere_calibrate_cli PUBLIC ss::calib ss::core PRIVATE ss_app_cli)
ss_warnings(sphere_calibrate_cli)
add_executable(sphere_calibrate main.cpp)
target_link_libraries(sphere_calibrate PRIVATE sphere_calibrate_cli ss::calib ss::core)
ss_warnings(sphere_calibrate)
ss_compile_bound(sphere_calibrate)  # a thin app: the work is in the libraries
