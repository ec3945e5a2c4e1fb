#include "catalog.hpp"

#include <algorithm>

#include "http_error.hpp"
#include "ss/apps/outputs.hpp"
#include "ss/core/check.hpp"

namespace ss::studio {

namespace fs = std::filesystem;

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::vector<std::string> list(const fs::path& folder, bool styles) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string ext = ss::apps::lower_extension(it->path().string());
    const auto& meshes = studio_mesh_extensions();
    if (styles && ext == ".json") names.push_back(it->path().stem().string());
    if (!styles && !ext.empty() && std::find(meshes.begin(), meshes.end(), ext.substr(1)) != meshes.end()) {
      names.push_back(it->path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

const std::string& preferred(const std::vector<std::string>& names, std::initializer_list<const char*> wanted) {
  for (const char* w : wanted) {
    const auto it = std::find(names.begin(), names.end(), w);
    if (it != names.end()) return *it;
  }
  return names.front();
}

}  // namespace

const std::vector<std::string>& studio_mesh_extensions() {
  static const std::vector<std::string> exts = {"obj", "off", "ply", "stl", "gltf", "glb"};
  return exts;
}

Catalog Catalog::scan(const fs::path& data) {
  Catalog c;
  c.data_ = data;
  c.styles_ = list(data / "styles", true);
  c.meshes_ = list(data / "meshes", false);
  if (c.styles_.empty()) ss::fail_input("data folder", data.string(), "has no styles/*.json");
  if (c.meshes_.empty()) ss::fail_input("data folder", data.string(), "has no meshes/ in a format the studio takes");
  return c;
}

fs::path Catalog::style_path(const std::string& name) const {
  if (std::find(styles_.begin(), styles_.end(), name) == styles_.end()) {
    throw HttpError(404, "no bundled style '" + name + "' (there are: " + joined(styles_) + ")");
  }
  return data_ / "styles" / (name + ".json");
}

fs::path Catalog::mesh_path(const std::string& name) const {
  if (std::find(meshes_.begin(), meshes_.end(), name) == meshes_.end()) {
    throw HttpError(404, "no bundled mesh '" + name + "' (there are: " + joined(meshes_) + ")");
  }
  return data_ / "meshes" / name;
}

const std::string& Catalog::first_style() const { return preferred(styles_, {"pencil_hatching"}); }
const std::string& Catalog::first_mesh() const { return preferred(meshes_, {"bunny.obj"}); }

}  // namespace ss::studio
