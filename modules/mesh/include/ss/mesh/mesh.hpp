// A triangle mesh ready to render: positions, unit vertex normals and triangles, plus a report of
// what loading found. Files are parsed by OpenMesh (OBJ, OFF, PLY, STL, OM) or assimp (glTF 2.0,
// GLB, FBX, COLLADA); the checks,
// triangulation, welding, edge statistics and normals are ours (see modules/mesh/README.md).
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace ss::mesh {

// How vertex normals are computed from the faces around a vertex.
//   angle: each face weighted by its corner angle at the vertex (Thürmer and Wüthrich), the default;
//   area:  each face weighted by its area;
//   face:  no averaging; every triangle is flat (its vertices are not shared).
enum class NormalMode { Angle, Area, Face };

std::string_view to_string(NormalMode m);
// "angle", "area" or "face"; throws std::invalid_argument naming `field` otherwise.
NormalMode parse_normal_mode(std::string_view s, std::string_view field = "normals");

// Which of the file's axes points up. Our world is y-up (the camera's elevation is about y), as
// OBJ, PLY and glTF files usually are; CAD, STL and Blender exports are often z-up.
enum class UpAxis { Y, Z };

std::string_view to_string(UpAxis a);
// "y" or "z"; throws std::invalid_argument naming `field` otherwise.
UpAxis parse_up_axis(std::string_view s, std::string_view field = "up_axis");

struct LoadOptions {
  bool weld = false;              // merge vertices closer than weld_tolerance (a file's split seams)
  double weld_tolerance = 1e-6;   // fraction of the bounding-box diagonal, in [0, 0.01]
  NormalMode normals = NormalMode::Angle;
  double crease_angle_deg = 180;  // faces meeting at more than this many degrees get separate
                                  // normals along their edge; in (0, 180], 180 = smooth everywhere
  UpAxis up_axis = UpAxis::Y;     // z: the mesh is turned so that the file's +z points up (+y) and its
                                  // -y towards the default camera (+z); nothing else changes

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// What loading found. Counts are after welding and dropping, unless named input_*.
struct MeshReport {
  std::string source;                  // the file path, or what generated the mesh
  std::size_t input_vertices = 0;      // as read
  std::size_t input_faces = 0;         // polygons as read (before triangulation)
  std::size_t vertices = 0;            // distinct positions used by the triangles
  std::size_t faces = 0;               // triangles kept
  std::size_t triangulated_polygons = 0;  // input faces with more than three corners
  std::size_t welded_vertices = 0;     // input vertices merged into an earlier one
  std::size_t unreferenced_vertices = 0;  // input vertices no kept triangle uses (dropped)
  std::size_t degenerate_dropped = 0;  // triangles with a repeated corner or zero area, and faces
                                       // the parser itself discarded as degenerate
  std::size_t boundary_edges = 0;      // edges of exactly one triangle
  std::size_t nonmanifold_edges = 0;   // edges of three or more triangles
  std::size_t misoriented_edges = 0;   // edges of two triangles that run them the same way
  std::size_t render_vertices = 0;     // vertices after splitting at creases (or per face)
  // Every edge has two triangles running it opposite ways: a closed, oriented surface. The
  // renderer culls back faces of such meshes (they cannot be seen from outside).
  bool closed = false;
  std::size_t inverted_components_flipped = 0;  // closed parts with negative volume, turned outward

  std::string summary() const;  // one line, for logs and --stats
};

struct Sphere {
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  float radius = 0;
};

struct Mesh {
  std::vector<Eigen::Vector3f> positions;               // one per render vertex
  std::vector<Eigen::Vector3f> normals;                 // unit, one per render vertex
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  MeshReport report;

  // Centre of the bounding box, radius the largest distance from it to a vertex.
  Sphere bounding_sphere() const;
  // Throws std::invalid_argument unless the arrays agree, indices are in range, there is at least
  // one triangle, positions are finite and normals unit.
  void check() const;
};

// Vertices and polygons as a file holds them, before any checking: indices may be out of range.
struct PolygonSoup {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> face_sizes;    // corners of each face
  std::vector<std::int64_t> face_indices;   // all faces' corners, concatenated
  std::size_t parser_dropped = 0;           // faces the parser discarded (counted as degenerate)

  void add_face(std::initializer_list<std::int64_t> corners);
  void add_triangle(std::int64_t a, std::int64_t b, std::int64_t c);
  // Appends another soup's points (moved by `offset`) and faces.
  void append(const PolygonSoup& other, const Eigen::Vector3f& offset = Eigen::Vector3f::Zero());
  std::size_t face_count() const { return face_sizes.size(); }
};

// The largest mesh load() accepts: files up to ss::kMaxInputFileBytes (1 GiB), and at most this many
// vertices and faces as the file declares or holds them (OBJ lines, the PLY/OFF/OM header counts,
// the binary STL triangle count). Both are checked before OpenMesh parses (and allocates) anything.
inline constexpr std::size_t kMaxMeshVertices = 20'000'000;
inline constexpr std::size_t kMaxMeshFaces = 20'000'000;

// Extensions load() reads (any case): obj, off, ply, stl, om through OpenMesh; gltf, glb, fbx, dae
// through assimp.
const std::vector<std::string>& supported_extensions();

// Reads a mesh through OpenMesh or assimp and builds it. Throws ss::InputError naming the file for a
// missing, unreadable or empty file, an unknown format, a file the parser cannot read, a glTF whose
// declared counts or byte ranges do not fit it, a scene over the limits, non-finite coordinates,
// out-of-range indices and a mesh with no faces left. A scene's meshes are flattened into one,
// each node's transforms applied.
Mesh load(const std::string& path, const LoadOptions& options = {});

// Reads the raw vertices and polygons (no checks beyond the file's, the size limits and, for glTF,
// the declared byte ranges).
PolygonSoup read_soup(const std::string& path);

// Checks, triangulates (fan), welds, drops degenerate triangles, counts edges and computes normals.
// `source` names the input in messages and the report. Throws ss::InputError as load() does.
Mesh build(const PolygonSoup& soup, const LoadOptions& options = {}, const std::string& source = "mesh");
// The same, and in `input_vertex` the soup's point each render vertex was made from (for a welded
// vertex, the point the others were merged into): what a mesh sequence carries from its first
// frame to the others (ss/mesh/sequence.hpp).
Mesh build(const PolygonSoup& soup, const LoadOptions& options, const std::string& source,
           std::vector<std::uint32_t>& input_vertex);

// Writes a soup through OpenMesh in the format of the path's extension; STL gets triangles (fan).
// binary: PLY, STL and OFF in their binary variants (OM is always binary, OBJ always text).
void save(const PolygonSoup& soup, const std::string& path, bool binary = false);

// The mesh's positions and triangles as a soup (normals are not kept).
PolygonSoup to_soup(const Mesh& mesh);

}  // namespace ss::mesh
