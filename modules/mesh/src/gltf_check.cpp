// glTF 2.0 files checked before assimp reads them. assimp trusts the counts and byte ranges a file
// declares, so a hostile file could make it allocate or read far beyond the file; the GLB container
// and the JSON are small and plain, so they are checked here against the file itself first.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "formats.hpp"
#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"

namespace ss::mesh::detail {

namespace {

using Json = nlohmann::json;

// Bytes of one component (glTF's componentType codes), 0 for none or an unknown code.
int component_bytes(const Json& j) {
  if (!j.contains("componentType") || !j["componentType"].is_number_integer()) return 0;
  switch (j["componentType"].get<int>()) {
    case 5120: case 5121: return 1;  // byte, unsigned byte
    case 5122: case 5123: return 2;  // short, unsigned short
    case 5125: case 5126: return 4;  // unsigned int, float
    default: return 0;
  }
}

// Components of one element of an accessor type, 0 for an unknown type.
int type_components(const std::string& type) {
  for (const auto& [name, n] : {std::pair<const char*, int>{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}}) {
    if (type == name) return n;
  }
  return 0;
}

std::uint32_t u32_at(const std::vector<unsigned char>& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, &b[at], 4);
  return v;  // glTF is little-endian, as every machine we build for
}

class GltfChecker {
 public:
  GltfChecker(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(const std::string& problem) const { fail_input("mesh", path_, problem); }

  // A non-negative integer field, or `fallback` when absent.
  std::uint64_t count(const Json& j, const char* key, const std::string& where, std::uint64_t fallback = 0) const {
    if (!j.contains(key)) return fallback;
    const Json& v = j[key];
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
      fail(where + ": '" + key + "' must be a non-negative integer");
    }
    return v.get<std::uint64_t>();
  }

  const Json& array(const Json& doc, const char* key) const {
    static const Json empty = Json::array();
    if (!doc.contains(key)) return empty;
    if (!doc[key].is_array()) fail(std::string("'") + key + "' must be an array");
    return doc[key];
  }

  void check(const Json& doc, std::uint64_t bin_chunk, bool glb) {
    if (!doc.is_object()) fail("glTF: the JSON is not an object");
    const Json& asset = doc.contains("asset") ? doc["asset"] : Json();
    const std::string version = asset.is_object() && asset.contains("version") && asset["version"].is_string()
                                    ? asset["version"].get<std::string>()
                                    : "";
    if (version.rfind("2.", 0) != 0) fail("glTF asset version '" + version + "'; only glTF 2.0 is read");
    check_buffers(array(doc, "buffers"), bin_chunk, glb);
    check_views(array(doc, "bufferViews"));
    check_accessors(array(doc, "accessors"));
    check_meshes(array(doc, "meshes"));
    check_nodes(array(doc, "nodes"));
  }

 private:
  void check_buffers(const Json& buffers, std::uint64_t bin_chunk, bool glb) {
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      const std::string where = "buffer " + std::to_string(i);
      const Json& b = buffers[i];
      if (!b.is_object()) fail(where + " is not an object");
      const std::uint64_t length = count(b, "byteLength", where);
      if (length > kMaxInputFileBytes) fail(where + " declares " + std::to_string(length) + " bytes; the limit is 1 GiB");
      buffer_lengths_.push_back(length);
      if (!b.contains("uri")) {
        if (!glb || i != 0) fail(where + " has no 'uri' (only a GLB's first buffer may be its BIN chunk)");
        if (length > bin_chunk) {
          fail(where + " declares " + std::to_string(length) + " bytes but the GLB's BIN chunk has " +
               std::to_string(bin_chunk) + " (a truncated file?)");
        }
        continue;
      }
      if (!b["uri"].is_string()) fail(where + ": 'uri' must be a string");
      const std::string uri = b["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) {
        const std::size_t comma = uri.find(',');
        const std::uint64_t decoded = comma == std::string::npos ? 0 : (uri.size() - comma - 1) / 4 * 3;
        if (decoded + 2 < length) {
          fail(where + "'s data URI holds fewer bytes than the " + std::to_string(length) + " it declares");
        }
        continue;
      }
      check_external(uri, length, where);
    }
  }

  // A buffer in a file beside the glTF: a relative path that stays inside its folder, and as long as declared.
  void check_external(const std::string& uri, std::uint64_t length, const std::string& where) {
    const std::filesystem::path rel(uri);
    bool escapes = uri.empty() || rel.is_absolute() || uri.find(':') != std::string::npos || uri.find('%') != std::string::npos;
    for (const auto& part : rel) escapes = escapes || part == "..";
    if (escapes) fail(where + " '" + uri + "': a buffer must be a relative file inside the glTF's folder");
    const std::filesystem::path file = std::filesystem::path(path_).parent_path() / rel;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail(where + " '" + uri + "': no such file beside the glTF");
    const std::uint64_t size = std::filesystem::file_size(file, ec);
    if (ec || size < length) {
      fail(where + " '" + uri + "' has " + std::to_string(size) + " bytes but declares " + std::to_string(length));
    }
  }

  void check_views(const Json& views) {
    for (std::size_t i = 0; i < views.size(); ++i) {
      const std::string where = "bufferView " + std::to_string(i);
      const Json& v = views[i];
      if (!v.is_object()) fail(where + " is not an object");
      const std::uint64_t buffer = count(v, "buffer", where, ~0ull), offset = count(v, "byteOffset", where),
                          length = count(v, "byteLength", where), stride = count(v, "byteStride", where);
      if (buffer >= buffer_lengths_.size()) fail(where + " names buffer " + std::to_string(buffer) + ", which does not exist");
      if (offset > buffer_lengths_[buffer] || length > buffer_lengths_[buffer] - offset) {
        fail(where + " (bytes " + std::to_string(offset) + " to " + std::to_string(offset + length) + ") runs past buffer " +
             std::to_string(buffer) + " (" + std::to_string(buffer_lengths_[buffer]) + " bytes)");
      }
      if (v.contains("byteStride") && (stride < 4 || stride > 252)) fail(where + ": byteStride must be 4 to 252");
      views_.push_back({length, stride});
    }
  }

  void check_accessors(const Json& accessors) {
    for (std::size_t i = 0; i < accessors.size(); ++i) {
      const std::string where = "accessor " + std::to_string(i);
      const Json& a = accessors[i];
      if (!a.is_object()) fail(where + " is not an object");
      const std::uint64_t n = count(a, "count", where);
      const std::size_t limit = 3 * kMaxMeshFaces;  // the most any accessor of a mesh we accept can hold
      if (n > limit) fail(where + " declares " + std::to_string(n) + " elements; the limit is " + std::to_string(limit));
      const int size = component_bytes(a);
      if (size == 0) fail(where + ": unknown componentType");
      const std::string type = a.contains("type") && a["type"].is_string() ? a["type"].get<std::string>() : "";
      const int components = type_components(type);
      if (components == 0) fail(where + ": unknown type '" + type + "'");
      counts_.push_back(n);
      if (a.contains("sparse")) check_sparse(a["sparse"], n, std::uint64_t(size) * components, where);
      if (!a.contains("bufferView") || n == 0) continue;  // all zeros (or sparse on zeros)
      const std::uint64_t view = count(a, "bufferView", where);
      if (view >= views_.size()) fail(where + " names bufferView " + std::to_string(view) + ", which does not exist");
      const std::uint64_t element = std::uint64_t(size) * components;
      const std::uint64_t stride = views_[view].stride ? views_[view].stride : element;
      const std::uint64_t needed = count(a, "byteOffset", where) + stride * (n - 1) + element;
      if (needed > views_[view].length) {
        fail(where + " needs " + std::to_string(needed) + " bytes but bufferView " + std::to_string(view) + " has " +
             std::to_string(views_[view].length));
      }
    }
  }

  // Sparse values: at most the accessor's count, their indices and values inside their views.
  void check_sparse(const Json& sparse, std::uint64_t n, std::uint64_t element, const std::string& accessor) {
    const std::string where = accessor + " (sparse)";
    if (!sparse.is_object()) fail(where + " is not an object");
    const std::uint64_t k = count(sparse, "count", where);
    if (k > n) fail(where + " replaces " + std::to_string(k) + " of " + std::to_string(n) + " elements");
    for (const char* part : {"indices", "values"}) {
      if (!sparse.contains(part) || !sparse[part].is_object()) fail(where + " has no '" + part + "'");
      const Json& p = sparse[part];
      const std::uint64_t view = count(p, "bufferView", where, ~0ull);
      if (view >= views_.size()) fail(where + " names bufferView " + std::to_string(view) + ", which does not exist");
      const std::uint64_t each = std::string(part) == "values" ? element : std::uint64_t(component_bytes(p));
      if (each == 0) fail(where + ": unknown componentType");
      if (count(p, "byteOffset", where) + k * each > views_[view].length) {
        fail(where + "'s " + part + " run past bufferView " + std::to_string(view));
      }
    }
  }

  // Positions over all primitives, before instancing (read_with_assimp counts the instances).
  void check_meshes(const Json& meshes) {
    std::uint64_t vertices = 0, faces = 0;
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const Json& mesh = meshes[m];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (const Json& p : mesh["primitives"]) {
        if (!p.is_object() || !p.contains("attributes") || !p["attributes"].is_object()) continue;
        const std::string where = "mesh " + std::to_string(m);
        const std::uint64_t position = count(p["attributes"], "POSITION", where, ~0ull);
        if (position == ~0ull) continue;
        if (position >= counts_.size()) fail(where + " names accessor " + std::to_string(position) + ", which does not exist");
        vertices += counts_[position];
        const std::uint64_t indices = count(p, "indices", where, ~0ull);
        if (indices != ~0ull && indices >= counts_.size()) {
          fail(where + " names accessor " + std::to_string(indices) + ", which does not exist");
        }
        faces += (indices == ~0ull ? counts_[position] : counts_[indices]) / 3;
      }
    }
    if (vertices > kMaxMeshVertices) {
      fail("declares " + std::to_string(vertices) + " vertices; the limit is " + std::to_string(kMaxMeshVertices));
    }
    if (faces > kMaxMeshFaces) {
      fail("declares " + std::to_string(faces) + " faces; the limit is " + std::to_string(kMaxMeshFaces));
    }
  }

  // The node tree: children that exist, one parent each, no cycle, at most kMaxSceneDepth deep
  // (assimp follows it by recursion). Walked without recursion here.
  void check_nodes(const Json& nodes) {
    const std::size_t n = nodes.size();
    std::vector<std::size_t> parent(n, n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!nodes[i].is_object() || !nodes[i].contains("children")) continue;
      const Json& children = nodes[i]["children"];
      if (!children.is_array()) fail("node " + std::to_string(i) + ": 'children' must be an array");
      for (const Json& c : children) {
        if (!c.is_number_unsigned() || c.get<std::uint64_t>() >= n)
          fail("node " + std::to_string(i) + " has a child that does not exist");
        const std::size_t k = c.get<std::size_t>();
        if (k == i) fail("node " + std::to_string(i) + " is its own child");
        if (parent[k] != n) fail("node " + std::to_string(k) + " has more than one parent (the nodes must form trees)");
        parent[k] = i;
      }
    }
    std::vector<std::size_t> depth(n, 0);  // 1 for a root; 0: not known yet
    std::vector<std::size_t> path;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t k = i;
      path.clear();
      while (depth[k] == 0) {  // up to a root or to a node whose depth is known
        path.push_back(k);
        if (path.size() > n) fail("the nodes' children form a cycle");
        if (parent[k] == n) break;
        k = parent[k];
      }
      std::size_t d = depth[k];  // 0 when the walk ended on a root (then the root is path's last)
      for (std::size_t j = path.size(); j-- > 0;) depth[path[j]] = ++d;
      if (d > kMaxSceneDepth) fail("the node tree is more than " + std::to_string(kMaxSceneDepth) + " levels deep");
    }
  }

  struct View {
    std::uint64_t length, stride;
  };
  std::string path_;
  std::vector<std::uint64_t> buffer_lengths_, counts_;
  std::vector<View> views_;
};

}  // namespace

void check_gltf(const std::vector<unsigned char>& b, const std::string& ext, const std::string& path) {
  GltfChecker checker(path);
  std::string_view json(reinterpret_cast<const char*>(b.data()), b.size());
  std::uint64_t bin_chunk = 0;
  const bool glb = ext == "glb";
  if (glb) {
    // Header: magic "glTF", version, total length; then chunks of (length, type, data).
    if (b.size() < 20 || std::memcmp(b.data(), "glTF", 4) != 0) checker.fail("not a GLB file (no 'glTF' header)");
    if (u32_at(b, 4) != 2) checker.fail("GLB version " + std::to_string(u32_at(b, 4)) + "; only glTF 2.0 is read");
    if (u32_at(b, 8) != b.size()) {
      checker.fail("GLB header says " + std::to_string(u32_at(b, 8)) + " bytes but the file has " + std::to_string(b.size()) +
                   (u32_at(b, 8) > b.size() ? " (truncated)" : ""));
    }
    const std::uint64_t json_length = u32_at(b, 12);
    if (std::memcmp(&b[16], "JSON", 4) != 0) checker.fail("GLB: the first chunk is not JSON");
    if (json_length > b.size() - 20) checker.fail("GLB: the JSON chunk runs past the end of the file (truncated)");
    json = json.substr(20, json_length);
    const std::uint64_t next = 20 + json_length;
    if (next + 8 <= b.size()) {
      const std::uint64_t bin_length = u32_at(b, next);
      if (std::memcmp(&b[next + 4], "BIN\0", 4) != 0) checker.fail("GLB: the second chunk is not BIN");
      if (bin_length > b.size() - next - 8) checker.fail("GLB: the BIN chunk runs past the end of the file (truncated)");
      bin_chunk = bin_length;
    } else if (next != b.size()) {
      checker.fail("GLB: a partial chunk header after the JSON (truncated)");
    }
  }
  Json doc;
  try {
    doc = Json::parse(json);
  } catch (const Json::exception& e) {
    checker.fail(std::string("glTF: the JSON does not parse (") + e.what() + ")");
  }
  checker.check(doc, bin_chunk, glb);
}

}  // namespace ss::mesh::detail
