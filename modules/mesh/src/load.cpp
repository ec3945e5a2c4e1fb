// Reading meshes through OpenMesh's parsers into a polygon soup, exactly as the file has it.
//
// OpenMesh builds a halfedge mesh as it reads, which cannot hold non-manifold edges (it silently
// duplicates vertices) and rejects faces with bad indices with a note on its log. We record every
// vertex and face as the parser reports it instead, so that the checks in build() see the file.
// OpenMesh's text parsers also skip a vertex line whose numbers do not parse (nan, inf, 1e999),
// which would shift every later index, so text files get a light scan for such numbers first.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss/mesh/mesh.hpp"
#include "formats.hpp"
#include "openmesh_log.hpp"

namespace ss::mesh {

namespace {

using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

// Records what the parser reports, and still lets OpenMesh build its mesh (its readers use the
// returned handles, and the OM format arrives as halfedges).
class RecordingImporter : public OpenMesh::IO::ImporterT<PolyMesh> {
  using Base = OpenMesh::IO::ImporterT<PolyMesh>;

 public:
  RecordingImporter(PolyMesh& mesh, PolygonSoup& soup) : Base(mesh), soup_(soup) {}

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override { return note(Base::add_vertex(p)); }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override { return note(Base::add_vertex(p)); }
  OpenMesh::VertexHandle add_vertex() override { return note(Base::add_vertex()); }

  OpenMesh::FaceHandle add_face(const VHandles& corners) override {
    soup_.face_sizes.push_back(std::uint32_t(corners.size()));
    for (const auto& v : corners) soup_.face_indices.push_back(v.idx());
    return Base::add_face(corners);
  }
  OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle h) override {
    halfedge_faces_ = true;
    return Base::add_face(h);
  }

  std::size_t vertices_added() const { return vertices_added_; }
  bool halfedge_faces() const { return halfedge_faces_; }

 private:
  OpenMesh::VertexHandle note(OpenMesh::VertexHandle v) {
    ++vertices_added_;
    return v;
  }
  PolygonSoup& soup_;
  std::size_t vertices_added_ = 0;
  bool halfedge_faces_ = false;
};

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// What a scan of a text file found.
struct TextCounts {
  bool text = false;
  std::size_t vertex_lines = 0;  // OBJ 'v' lines
  std::size_t face_lines = 0;    // OBJ 'f' lines
};

// Refuses a number token that strtod reads whole but that is not a finite float.
void check_number(const std::string& tok, std::size_t line, const std::string& path) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end != '\0') return;  // not a number: the parser's business
  if (!std::isfinite(v) || std::abs(v) > double(FLT_MAX)) {
    fail_input("mesh", path, "line " + std::to_string(line) + ": coordinate '" + tok + "' is not a finite number");
  }
}

// Binary STL: an 80-byte header, a triangle count, then 50 bytes per triangle (normal, three
// corners, attribute). OpenMesh merges corners by position, which NaN defeats silently.
void check_binary_stl(const std::vector<unsigned char>& bytes, const std::string& path) {
  if (bytes.size() < 84) return;  // OpenMesh will refuse it
  std::uint32_t count;
  std::memcpy(&count, &bytes[80], 4);
  if (count > kMaxMeshFaces) {
    fail_input("mesh", path, "declares " + std::to_string(count) + " triangles; the limit is " + std::to_string(kMaxMeshFaces));
  }
  if (bytes.size() < 84 + std::uint64_t(count) * 50) {
    fail_input("mesh", path, "binary STL declares " + std::to_string(count) + " triangles (" +
                                 std::to_string(84 + std::uint64_t(count) * 50) + " bytes) but the file has only " +
                                 std::to_string(bytes.size()) + " bytes");
  }
  for (std::uint32_t t = 0; t < count; ++t) {
    for (int k = 0; k < 9; ++k) {
      float v;
      std::memcpy(&v, &bytes[84 + std::size_t(t) * 50 + 12 + 4 * k], 4);
      if (!std::isfinite(v)) {
        fail_input("mesh", path, "triangle " + std::to_string(t) + " has a non-finite coordinate (" + std::to_string(v) + ")");
      }
    }
  }
}

void check_count(std::uint64_t n, std::size_t limit, const char* what, const std::string& path) {
  if (n > limit) {
    fail_input("mesh", path, "declares " + std::to_string(n) + " " + what + "; the limit is " + std::to_string(limit));
  }
}

// The counts a header declares (PLY "element vertex N", text OFF "nv nf ne", OM's header), refused
// over the limits before OpenMesh reserves memory for them.
// Every vertex and face takes more than one byte in any format, so a count above the file's size is a lie.
void check_declared_counts(const std::vector<unsigned char>& bytes, const std::string& ext, const std::string& path) {
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const auto declared = [&](std::uint64_t n, std::size_t limit, const char* what, const std::string& p) {
    check_count(n, limit, what, p);
    if (n > bytes.size()) {
      fail_input("mesh", p, "declares " + std::to_string(n) + " " + what + " but the file has only " +
                                std::to_string(bytes.size()) + " bytes");
    }
  };
  if (ext == "ply") {
    const std::size_t hdr = all.find("end_header");
    std::istringstream in{std::string(all.substr(0, hdr == std::string_view::npos ? std::min<std::size_t>(all.size(), 65536) : hdr))};
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string kw, name;
      std::uint64_t n = 0;
      if (ls >> kw >> name >> n && kw == "element") {
        if (name == "vertex") declared(n, kMaxMeshVertices, "vertices", path);
        else if (name == "face") declared(n, kMaxMeshFaces, "faces", path);
      }
    }
  } else if (ext == "off") {
    const std::size_t eol = std::min(all.find('\n'), all.size());
    if (all.substr(0, eol).find("BINARY") != std::string_view::npos) {
      if (bytes.size() >= eol + 1 + 8) {
        std::uint32_t nv, nf;
        std::memcpy(&nv, &bytes[eol + 1], 4);
        std::memcpy(&nf, &bytes[eol + 5], 4);
        declared(nv, kMaxMeshVertices, "vertices", path);
        declared(nf, kMaxMeshFaces, "faces", path);
      }
      return;
    }
    // The first line with numbers after the keyword (it may also follow the keyword on its line).
    std::istringstream in{std::string(all.substr(0, std::min<std::size_t>(all.size(), 65536)))};
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
      if (const std::size_t hash = line.find('#'); hash != std::string::npos) line = line.substr(0, hash);
      if (first) {
        first = false;
        const std::size_t k = line.find("OFF");
        if (k == std::string::npos) return;
        line = line.substr(k + 3);
      }
      std::istringstream ls(line);
      double nv = 0, nf = 0;
      if (!(ls >> nv)) continue;
      // OpenMesh reads the counts as ints and reserves them: a missing or negative count would
      // reserve whatever it holds (fuzz finding: "OFF/" asked for 53 GB).
      if (!(ls >> nf) || !(nv >= 0) || !(nf >= 0)) {
        fail_input("mesh", path, "OFF header: expected non-negative vertex and face counts on one line");
      }
      declared(std::uint64_t(std::min(nv, 1e18)), kMaxMeshVertices, "vertices", path);
      declared(std::uint64_t(std::min(nf, 1e18)), kMaxMeshFaces, "faces", path);
      return;
    }
    fail_input("mesh", path, "OFF header without vertex and face counts");
  } else if (ext == "om") {
    // Header: magic "OM", mesh type, version, then n_vertices, n_faces, n_edges (uint32 each).
    if (bytes.size() >= 16 && bytes[0] == 'O' && bytes[1] == 'M') {
      std::uint32_t nv, nf, ne;
      std::memcpy(&nv, &bytes[4], 4);
      std::memcpy(&nf, &bytes[8], 4);
      std::memcpy(&ne, &bytes[12], 4);
      declared(nv, kMaxMeshVertices, "vertices", path);
      declared(nf, kMaxMeshFaces, "faces", path);
      check_count(ne, 3 * kMaxMeshFaces, "edges", path);
    }
  }
}

TextCounts scan_text(const std::vector<unsigned char>& bytes, const std::string& ext, const std::string& path) {
  TextCounts counts;
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  auto starts = [&](std::string_view s) { return all.substr(0, s.size()) == s; };
  enum class Kind { Obj, Off, Ply, Stl } kind;
  if (ext == "obj") {
    kind = Kind::Obj;
  } else if (ext == "off") {
    // "OFF", "COFF", "NOFF", "STNOFF", "4OFF" ... followed by BINARY for the binary variant.
    const std::size_t eol = std::min(all.find('\n'), all.size());
    if (all.substr(0, eol).find("BINARY") != std::string_view::npos) return counts;
    kind = Kind::Off;
  } else if (ext == "ply") {
    const std::size_t hdr = all.find("end_header");
    if (hdr == std::string_view::npos || all.substr(0, hdr).find("format ascii") == std::string_view::npos) return counts;
    kind = Kind::Ply;
  } else if (ext == "stl") {
    // Binary STL has an 80-byte header that may itself start with "solid"; text STL has "facet".
    if (!starts("solid") || all.substr(0, 1024).find("facet") == std::string_view::npos) {
      check_binary_stl(bytes, path);
      return counts;
    }
    kind = Kind::Stl;
  } else {
    return counts;
  }
  counts.text = true;
  bool in_body = kind != Kind::Ply && kind != Kind::Off;
  std::size_t line_no = 0, pos = 0;
  std::string tok;
  while (pos < all.size()) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    std::string_view line = all.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos && kind != Kind::Ply) line = line.substr(0, hash);
    std::istringstream in{std::string(line)};
    std::string first;
    if (!(in >> first)) continue;
    if (!in_body) {  // OFF: the first line is the keyword; PLY: everything up to end_header
      if (kind == Kind::Off) in_body = true;
      if (kind == Kind::Ply && first == "end_header") in_body = true;
      if (kind == Kind::Off && first.find("OFF") == std::string::npos) check_number(first, line_no, path);
      if (kind == Kind::Off) {
        while (in >> tok) check_number(tok, line_no, path);
      }
      continue;
    }
    switch (kind) {
      case Kind::Obj:
        if (first == "v") {
          ++counts.vertex_lines;
          for (int k = 0; k < 3 && in >> tok; ++k) check_number(tok, line_no, path);
        } else if (first == "f") {
          ++counts.face_lines;
        }
        break;
      case Kind::Stl:
        if (first == "vertex") {
          while (in >> tok) check_number(tok, line_no, path);
        }
        break;
      case Kind::Off:
      case Kind::Ply:
        check_number(first, line_no, path);
        while (in >> tok) check_number(tok, line_no, path);
        break;
    }
  }
  return counts;
}

}  // namespace

const std::vector<std::string>& supported_extensions() {
  static const std::vector<std::string> exts = {"obj", "off", "ply", "stl", "om", "gltf", "glb", "fbx", "dae"};
  return exts;
}

PolygonSoup read_soup(const std::string& path) {
  const std::string ext = lower_extension(path);
  const auto& exts = supported_extensions();
  if (std::find(exts.begin(), exts.end(), ext) == exts.end()) {
    std::string expected = "expected ";
    for (std::size_t i = 0; i < exts.size(); ++i) expected += (i ? i + 1 == exts.size() ? " or ." : ", ." : ".") + exts[i];
    fail_input("mesh", path, (ext.empty() ? "has no extension; " : "unknown format '." + ext + "'; ") + expected);
  }
  if (std::filesystem::is_directory(path)) fail_input("mesh", path, "is a directory, not a file");
  const std::vector<unsigned char> bytes = read_file(path, "mesh");  // missing, unreadable, empty, over 1 GiB
  if (detail::read_by_assimp(ext)) {
    if (ext == "gltf" || ext == "glb") detail::check_gltf(bytes, ext, path);
    else detail::check_nesting(bytes, ext, path);
    return detail::read_with_assimp(path, ext);
  }
  check_declared_counts(bytes, ext, path);
  const TextCounts counts = scan_text(bytes, ext, path);
  check_count(counts.vertex_lines, kMaxMeshVertices, "vertices", path);
  check_count(counts.face_lines, kMaxMeshFaces, "faces", path);

  PolygonSoup soup;
  PolyMesh pm;
  RecordingImporter importer(pm, soup);
  OpenMesh::IO::Options opt;
  bool ok = false;
  std::string log;
  {
    detail::OpenMeshLogCapture capture;
    ok = OpenMesh::IO::IOManager().read(path, importer, opt);
    log = capture.text();
  }
  if (!ok) {
    while (!log.empty() && std::isspace(static_cast<unsigned char>(log.back()))) log.pop_back();
    fail_input("mesh", path, "OpenMesh cannot read it as ." + ext + (log.empty() ? std::string() : " (" + log + ")"));
  }
  soup.points.resize(importer.vertices_added());
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const auto p = pm.point(PolyMesh::VertexHandle(int(i)));
    soup.points[i] = Eigen::Vector3f(p[0], p[1], p[2]);
  }
  if (importer.halfedge_faces()) {  // OM: the faces exist only in OpenMesh's mesh
    soup.face_sizes.clear();
    soup.face_indices.clear();
    for (const auto fh : pm.faces()) {
      std::uint32_t n = 0;
      for (const auto vh : pm.fv_range(fh)) {
        soup.face_indices.push_back(vh.idx());
        ++n;
      }
      soup.face_sizes.push_back(n);
    }
  }
  if (counts.text && ext == "obj") {
    if (counts.vertex_lines != soup.points.size()) {
      fail_input("mesh", path,
                 "has " + std::to_string(counts.vertex_lines) + " vertex lines but OpenMesh read " +
                     std::to_string(soup.points.size()) + " (a malformed 'v' line)");
    }
    // OpenMesh's OBJ reader drops faces with fewer than three distinct corners without a word.
    if (counts.face_lines > soup.face_sizes.size()) soup.parser_dropped = counts.face_lines - soup.face_sizes.size();
  }
  return soup;
}

Mesh load(const std::string& path, const LoadOptions& options) {
  options.check();
  return build(read_soup(path), options, path);
}

}  // namespace ss::mesh
