// The bundled styles and meshes a page may pick, listed once at start from the data folder. A
// request names one of them; only names from these lists ever become paths.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ss::studio {

class Catalog {
 public:
  // Lists <data>/styles/*.json and <data>/meshes/* in the formats the studio takes. Throws
  // ss::InputError when the folder has no styles or no meshes.
  static Catalog scan(const std::filesystem::path& data);

  const std::vector<std::string>& styles() const { return styles_; }  // "pencil_hatching", sorted
  const std::vector<std::string>& meshes() const { return meshes_; }  // "bunny.obj", sorted
  // The file of a listed name; HttpError 404 naming the choices for any other.
  std::filesystem::path style_path(const std::string& name) const;
  std::filesystem::path mesh_path(const std::string& name) const;
  // What a new session shows: the first of a preferred few, else the first listed.
  const std::string& first_style() const;
  const std::string& first_mesh() const;

 private:
  std::filesystem::path data_;
  std::vector<std::string> styles_, meshes_;
};

// The mesh formats the studio takes, bundled or uploaded: obj, off, ply, stl, gltf, glb (the mesh
// loader's formats without FBX and COLLADA, whose files may name other files to read).
const std::vector<std::string>& studio_mesh_extensions();

}  // namespace ss::studio
