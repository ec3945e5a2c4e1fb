ss_add_module(NAME mesh
  SOURCES src/assimp_read.cpp src/build.cpp src/generate.cpp src/gltf_check.cpp src/load.cpp src/nesting_check.cpp src/save.cpp src/sequence.cpp
  DEPS ss::core Eigen3::Eigen
  PRIVATE_DEPS OpenMeshCore assimp::assimp nlohmann_json::nlohmann_json)

ss_add_test(mesh
  SOURCES test/build_test.cpp test/generate_test.cpp test/load_test.cpp test/scene_formats_test.cpp test/sequence_test.cpp
  DEPS ss::mesh OpenMeshCore assimp::assimp nlohmann_json::nlohmann_json)

# Writes the meshes our own code generates (data/scripts/make_meshes.sh runs it).
add_executable(mesh_generate tools/mesh_generate.cpp)
target_link_libraries(mesh_generate PRIVATE ss::mesh)
ss_warnings(mesh_generate)

# GCC 12 with the sanitizers reports a false -Wmaybe-uninitialized inside OpenMesh's property
# containers (header templates instantiated in our files); it is not our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(ss_mesh PRIVATE -Wno-maybe-uninitialized)
endif()
