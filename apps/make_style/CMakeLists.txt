add_executable(make_style make_style.cpp)
target_link_libraries(make_style PRIVATE ss::procedural CLI11::CLI11)
ss_warnings(make_style)
