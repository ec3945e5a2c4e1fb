// Writing through OpenMesh's writers, into memory first so that the file appears whole or not at all.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss/mesh/mesh.hpp"
#include "openmesh_log.hpp"

namespace ss::mesh {

void save(const PolygonSoup& soup, const std::string& path, bool binary) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  const auto& exts = supported_extensions();
  if (ext.size() < 2 || std::find(exts.begin(), exts.end(), ext.substr(1)) == exts.end()) {
    throw std::invalid_argument("save: output '" + path + "': extension '" + ext + "': expected .obj, .off, .ply, .stl or .om");
  }
  using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;
  PolyMesh pm;
  std::vector<PolyMesh::VertexHandle> vh;
  vh.reserve(soup.points.size());
  for (const auto& p : soup.points) vh.push_back(pm.add_vertex(PolyMesh::Point(p.x(), p.y(), p.z())));
  std::string log;
  std::ostringstream out;
  bool ok = false;
  {
    detail::OpenMeshLogCapture capture;
    std::vector<PolyMesh::VertexHandle> face;
    std::size_t k = 0;
    for (std::uint32_t n : soup.face_sizes) {
      face.clear();
      for (std::uint32_t j = 0; j < n; ++j) {
        const std::int64_t i = soup.face_indices[k + j];
        check_arg(i >= 0 && std::size_t(i) < vh.size(), "soup.face_indices", i, "an index below the point count");
        face.push_back(vh[std::size_t(i)]);
      }
      k += n;
      if (ext == ".stl") {  // STL holds triangles only
        for (std::uint32_t j = 1; j + 1 < n; ++j) pm.add_face(face[0], face[j], face[j + 1]);
      } else {
        pm.add_face(face);
      }
    }
    const std::size_t expected = ext == ".stl" ? [&] {
      std::size_t t = 0;
      for (std::uint32_t n : soup.face_sizes) t += n >= 3 ? n - 2 : 0;
      return t;
    }() : soup.face_sizes.size();
    if (pm.n_faces() != expected) {
      throw std::invalid_argument("save: '" + path + "': OpenMesh refused " + std::to_string(expected - pm.n_faces()) +
                                  " faces (non-manifold or repeated corners); it writes manifold meshes only");
    }
    OpenMesh::IO::Options opt;
    if (binary || ext == ".om") opt += OpenMesh::IO::Options::Binary;
    ok = OpenMesh::IO::write_mesh(pm, out, ext, opt, 7);  // 7 significant digits: float positions, small files
    log = capture.text();
  }
  if (!ok) throw std::runtime_error("save: OpenMesh cannot write '" + path + "' (" + log + ")");
  write_file_atomic(path, out.str());
}

}  // namespace ss::mesh
