add_executable(sphere_calibrate main.cpp)
target_link_libraries(sphere_calibrate PRIVATE ss::calib ss::core CLI11::CLI11)
ss_warnings(sphere_calibrate)
