// glTF 2.0 written by the tests themselves: meshes of triangles (float positions, uint32 indices)
// under a tree of nodes with their transforms, as a GLB (header, JSON chunk, BIN chunk) or as a
// .gltf JSON with its buffer in a separate .bin file.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ss::testing {

struct GltfMesh {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::uint32_t> indices;  // three per triangle
};

struct GltfNode {
  int mesh = -1;  // index into GltfScene::meshes, or none
  std::vector<int> children;
  std::optional<std::array<double, 3>> translation, scale;
  std::optional<std::array<double, 4>> rotation;  // quaternion x, y, z, w
  std::optional<std::array<double, 16>> matrix;   // column-major, instead of the three above
};

struct GltfScene {
  std::vector<GltfMesh> meshes;
  std::vector<GltfNode> nodes;
  std::vector<int> roots;  // the scene's top nodes
};

struct GltfFiles {
  nlohmann::json json;
  std::string bin;  // the one buffer: every mesh's positions, then its indices
};

inline GltfFiles gltf_files(const GltfScene& scene) {
  GltfFiles out;
  nlohmann::json& j = out.json;
  j["asset"] = {{"version", "2.0"}, {"generator", "stylespheres tests"}};
  j["scene"] = 0;
  j["scenes"] = nlohmann::json::array({nlohmann::json::object({{"nodes", scene.roots}})});
  const auto put = [&](const void* data, std::size_t bytes) {
    const std::size_t at = out.bin.size();
    out.bin.append(static_cast<const char*>(data), bytes);
    out.bin.resize((out.bin.size() + 3) / 4 * 4, '\0');
    return at;
  };
  for (const GltfMesh& m : scene.meshes) {
    std::array<float, 3> lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
    for (const auto& p : m.positions)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    const std::size_t view = j["bufferViews"].size();
    const std::size_t p_at = put(m.positions.data(), m.positions.size() * 12);
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", p_at}, {"byteLength", m.positions.size() * 12}, {"target", 34962}});
    const std::size_t i_at = put(m.indices.data(), m.indices.size() * 4);
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", i_at}, {"byteLength", m.indices.size() * 4}, {"target", 34963}});
    const std::size_t accessor = j["accessors"].size();
    j["accessors"].push_back({{"bufferView", view}, {"componentType", 5126}, {"count", m.positions.size()}, {"type", "VEC3"},
                              {"min", lo}, {"max", hi}});
    j["accessors"].push_back({{"bufferView", view + 1}, {"componentType", 5125}, {"count", m.indices.size()}, {"type", "SCALAR"}});
    nlohmann::json primitive = nlohmann::json::object();
    primitive["attributes"] = nlohmann::json::object({{"POSITION", accessor}});
    primitive["indices"] = accessor + 1;
    primitive["mode"] = 4;
    nlohmann::json mesh = nlohmann::json::object();
    mesh["primitives"] = nlohmann::json::array({primitive});
    j["meshes"].push_back(mesh);
  }
  for (const GltfNode& n : scene.nodes) {
    nlohmann::json node = nlohmann::json::object();
    if (n.mesh >= 0) node["mesh"] = n.mesh;
    if (!n.children.empty()) node["children"] = n.children;
    if (n.translation) node["translation"] = *n.translation;
    if (n.rotation) node["rotation"] = *n.rotation;
    if (n.scale) node["scale"] = *n.scale;
    if (n.matrix) node["matrix"] = *n.matrix;
    j["nodes"].push_back(node);
  }
  j["buffers"] = nlohmann::json::array({nlohmann::json::object({{"byteLength", out.bin.size()}})});
  return out;
}

// The GLB container around a JSON document and a BIN chunk.
inline std::string glb_bytes(const nlohmann::json& json, const std::string& bin) {
  std::string text = json.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  std::string padded = bin;
  padded.resize((padded.size() + 3) / 4 * 4, '\0');
  const auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::uint32_t total = std::uint32_t(12 + 8 + text.size() + (padded.empty() ? 0 : 8 + padded.size()));
  std::string out = "glTF" + u32(2) + u32(total) + u32(std::uint32_t(text.size())) + "JSON" + text;
  if (!padded.empty()) out += u32(std::uint32_t(padded.size())) + std::string("BIN\0", 4) + padded;
  return out;
}

inline std::string glb_bytes(const GltfScene& scene) {
  const GltfFiles f = gltf_files(scene);
  return glb_bytes(f.json, f.bin);
}

// The .gltf text naming `bin_name` (a file beside it) for its buffer; write f.bin there.
inline std::string gltf_text(GltfFiles& f, const std::string& bin_name) {
  f.json["buffers"][0]["uri"] = bin_name;
  return f.json.dump(1);
}

}  // namespace ss::testing

namespace ss::testing {

// A flat grid of (n + 1)^2 vertices and 2 n^2 triangles in the z = 0 plane, facing +z.
inline GltfMesh gltf_grid(int n) {
  GltfMesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.push_back({float(x) / n, float(y) / n, 0.f});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::uint32_t a = std::uint32_t(y * (n + 1) + x), b = a + 1, c = a + std::uint32_t(n) + 1, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  return m;
}

// A binary FBX of `depth` records nested in one another (and nothing else).
inline std::string fbx_nested_binary(int depth) {
  const auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  std::string out = std::string("Kaydara FBX Binary  \0\x1a\0", 23) + u32(7400);
  std::vector<std::size_t> starts;
  for (int d = 0; d < depth; ++d) {  // each: end offset (filled below), 0 properties, 0 bytes, name "N"
    starts.push_back(out.size());
    out += u32(0) + u32(0) + u32(0) + std::string("\x01N", 2);
  }
  for (int d = depth; d-- > 0;) {
    out += std::string(13, '\0');  // the null record that ends its nested list
    const std::uint32_t end = std::uint32_t(out.size());
    std::memcpy(&out[starts[std::size_t(d)]], &end, 4);
  }
  return out + std::string(13, '\0');
}

// Broken and hostile scene files, each to be refused with one line naming it: a truncated GLB,
// wrong magic and version, JSON that does not parse, counts and byte ranges the file cannot hold,
// a buffer outside the file's folder or missing, a node tree instancing one small mesh past the
// vertex limit (a small file that would flatten to over 20 million vertices), scenes nested 2,000
// levels deep (glTF, COLLADA, ASCII and binary FBX: assimp would recurse through them), garbage.
inline std::vector<std::pair<std::string, std::string>> hostile_scene_files() {
  GltfScene one;
  one.meshes.push_back(gltf_grid(4));
  one.nodes.push_back({});
  one.nodes[0].mesh = 0;
  one.roots = {0};
  const GltfFiles good = gltf_files(one);
  const std::string glb = glb_bytes(good.json, good.bin);
  const auto edited = [&](auto edit) {
    nlohmann::json j = good.json;
    edit(j);
    return glb_bytes(j, good.bin);
  };
  std::string bad_magic = glb, version_1 = glb;
  bad_magic[3] = 'X';
  version_1[4] = 1;
  std::string bad_json = glb;
  bad_json[20] = '#';
  GltfScene bomb;
  bomb.meshes.push_back(gltf_grid(49));  // 2,500 vertices
  bomb.nodes.push_back({});
  for (int i = 1; i <= 8001; ++i) {  // 8,001 instances: 20,002,500 vertices
    GltfNode n;
    n.mesh = 0;
    n.translation = std::array<double, 3>{double(i), 0, 0};
    bomb.nodes.push_back(n);
    bomb.nodes[0].children.push_back(i);
  }
  bomb.roots = {0};
  GltfScene deep;
  deep.meshes.push_back(gltf_grid(1));
  deep.nodes.resize(2000);
  for (int i = 0; i + 1 < 2000; ++i) deep.nodes[std::size_t(i)].children = {i + 1};
  deep.nodes.back().mesh = 0;
  deep.roots = {0};
  std::string dae = "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><library_visual_scenes><visual_scene id=\"s\">";
  for (int i = 0; i < 2000; ++i) dae += "<node>";
  for (int i = 0; i < 2000; ++i) dae += "</node>";
  dae += "</visual_scene></library_visual_scenes></COLLADA>";
  std::string fbx_text = "; FBX 7.4.0 project file\nObjects: ";
  for (int i = 0; i < 2000; ++i) fbx_text += "{ Model: ";
  fbx_text += std::string(2000, '}');
  return {
      {"truncated.glb", glb.substr(0, glb.size() * 7 / 10)},
      {"bad_magic.glb", bad_magic},
      {"version_1.glb", version_1},
      {"bad_json.glb", bad_json},
      {"huge_count.glb", edited([](nlohmann::json& j) { j["accessors"][0]["count"] = 4000000000ull; })},
      {"past_view.glb", edited([](nlohmann::json& j) { j["accessors"][1]["count"] = 100000; })},
      {"view_past_buffer.glb", edited([](nlohmann::json& j) { j["bufferViews"][1]["byteLength"] = 1 << 20; })},
      {"negative_offset.glb", edited([](nlohmann::json& j) { j["bufferViews"][0]["byteOffset"] = -64; })},
      {"escaping_buffer.gltf", [&] {
         nlohmann::json j = good.json;
         j["buffers"][0]["uri"] = "../../etc/passwd";
         return j.dump();
       }()},
      {"missing_buffer.gltf", [&] {
         nlohmann::json j = good.json;
         j["buffers"][0]["uri"] = "nowhere.bin";
         return j.dump();
       }()},
      {"instancing_bomb.glb", glb_bytes(bomb)},
      {"deep_nodes.glb", glb_bytes(deep)},
      {"cyclic_nodes.glb", edited([](nlohmann::json& j) { j["nodes"][0]["children"] = {0}; })},
      {"deep_nodes.dae", dae},
      {"deep_records.fbx", fbx_text},
      {"deep_binary_records.fbx", fbx_nested_binary(2000)},
      {"garbage.fbx", std::string("Kaydara FBX Binary  \0\x1a\0garbage", 31)},
      {"garbage.dae", "<?xml version=\"1.0\"?><COLLADA><library_geometries><geometry"},
  };
}

}  // namespace ss::testing
