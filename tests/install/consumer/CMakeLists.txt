# A project outside the tree that uses an installed stylespheres, as the README's Use section says:
#   cmake -S tests/install/consumer -B <dir> -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(stylespheres_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(stylespheres 0.1 REQUIRED COMPONENTS synth render analogy calib)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE stylespheres::synth stylespheres::render stylespheres::analogy
                                       stylespheres::calib)
target_compile_definitions(consumer PRIVATE STYLESPHERES_DATA="${stylespheres_DATA_DIR}")

# The test's own addition: one file that includes every installed header, which compiles only if
# no public header includes one that was not installed.
get_target_property(ss_include_dirs stylespheres::core INTERFACE_INCLUDE_DIRECTORIES)
list(GET ss_include_dirs 0 ss_include_dir)
file(GLOB_RECURSE ss_headers RELATIVE ${ss_include_dir} ${ss_include_dir}/ss/*.hpp)
set(ss_all_headers "")
foreach(header ${ss_headers})
  string(APPEND ss_all_headers "#include \"${header}\"\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp "${ss_all_headers}")
target_sources(consumer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
