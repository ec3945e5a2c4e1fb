// The formats read through assimp (glTF 2.0, FBX, COLLADA), beside OpenMesh's (private to the mesh
// module; load.cpp chooses by extension).
#pragma once

#include <string>
#include <vector>

#include "ss/mesh/mesh.hpp"

namespace ss::mesh::detail {

// The deepest node tree (or, in COLLADA and FBX, nesting of elements or records) accepted: assimp
// follows scenes by recursion, so a file nested a few hundred thousand levels would overflow the
// stack. Legitimate scenes nest a few levels.
inline constexpr std::size_t kMaxSceneDepth = 1000;

// Whether assimp reads files with this (lower-case) extension.
bool read_by_assimp(const std::string& ext);

// glTF 2.0 (.gltf, .glb), checked before assimp parses it: the GLB container, the JSON's buffers,
// buffer views and accessors (counts within the limits, every byte range inside its buffer), and
// external buffers (inside the file's folder, as long as they declare). Throws ss::InputError.
void check_gltf(const std::vector<unsigned char>& bytes, const std::string& ext, const std::string& path);

// COLLADA and FBX (ASCII and binary) refused when nested deeper than kMaxSceneDepth; glTF's node
// tree is checked by check_gltf. Throws ss::InputError.
void check_nesting(const std::vector<unsigned char>& bytes, const std::string& ext, const std::string& path);

// The scene flattened into one soup: every node's meshes with the node's transforms applied (a mesh
// used by several nodes appears once per node). Refuses a scene that instances more vertices or
// faces than the limits before copying any. assimp's log goes into the message, never to a stream.
PolygonSoup read_with_assimp(const std::string& path, const std::string& ext);

}  // namespace ss::mesh::detail
