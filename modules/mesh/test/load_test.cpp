// Loading through OpenMesh: every format and variant, and every refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "ss/core/check.hpp"
#include "ss/mesh/generate.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::mesh {
namespace {

// The message of the InputError that `f` throws (fails the test if it throws nothing else).
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(MeshLoad, EveryFormatReadsBackTheSameClosedBox) {
  testing::TempDir dir;
  const PolygonSoup quads = box(Eigen::Vector3d(1, 2, 3));
  struct Variant { const char* name; bool binary; };
  for (const Variant v : {Variant{"a.obj", false}, {"a.off", false}, {"b.off", true}, {"a.ply", false}, {"b.ply", true},
                          {"a.stl", false}, {"b.stl", true}, {"a.om", true}}) {
    SCOPED_TRACE(v.name);
    save(quads, dir.file(v.name), v.binary);
    const Mesh m = load(dir.file(v.name));
    EXPECT_EQ(m.report.vertices, 8u);
    EXPECT_EQ(m.report.faces, 12u);
    EXPECT_EQ(m.report.boundary_edges, 0u);
    EXPECT_EQ(m.report.nonmanifold_edges, 0u);
    EXPECT_TRUE(m.report.closed);
    // STL holds triangles; the others keep the quads, which we triangulate.
    EXPECT_EQ(m.report.triangulated_polygons, std::string(v.name).find(".stl") != std::string::npos ? 0u : 6u);
    const Sphere s = m.bounding_sphere();
    EXPECT_NEAR(s.radius, std::sqrt(14.0), 1e-5);
    EXPECT_LT(s.center.norm(), 1e-6);
  }
}

TEST(MeshLoad, UpperCaseExtensionsAndObjDetails) {
  testing::TempDir dir;
  // Negative (relative) indices, texture/normal references, comments, a quad and a pentagon.
  const std::string obj =
      "# comment\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nvt 0 0\nvn 0 0 1\n"
      "f 1/1/1 2/1/1 3/1/1 4/1/1\nf -5 -4 -3 -1 -2\n";
  const Mesh m = load(dir.write("X.OBJ", obj));
  EXPECT_EQ(m.report.input_faces, 2u);
  EXPECT_EQ(m.report.faces, 5u);
  EXPECT_EQ(m.report.triangulated_polygons, 2u);
  for (const auto& n : m.normals) EXPECT_NEAR(n.z(), 1.0, 1e-6);
}

TEST(MeshLoad, RefusesMissingUnreadableAndEmptyFiles) {
  testing::TempDir dir;
  EXPECT_TRUE(contains(refusal([&] { load(dir.file("nope.obj")); }), "nope.obj"));
  std::filesystem::create_directory(dir.file("folder.obj"));
  EXPECT_TRUE(contains(refusal([&] { load(dir.file("folder.obj")); }), "directory"));
  EXPECT_TRUE(contains(refusal([&] { load(dir.write("empty.ply", "")); }), "empty"));
}

TEST(MeshLoad, RefusesUnknownFormats) {
  testing::TempDir dir;
  const std::string e = refusal([&] { load(dir.write("a.xyz", "v 0 0 0\n")); });
  EXPECT_TRUE(contains(e, "unknown format '.xyz'")) << e;
  EXPECT_TRUE(contains(refusal([&] { load(dir.write("noext", "v 0 0 0\n")); }), "no extension"));
  // The right extension on the wrong content: OpenMesh finds no PLY header.
  EXPECT_TRUE(contains(refusal([&] { load(dir.write("fake.ply", "this is not a ply file\n")); }), "OpenMesh cannot read"));
}

TEST(MeshLoad, RefusesMeshesWithNoFaces) {
  testing::TempDir dir;
  const std::string e = refusal([&] { load(dir.write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")); });
  EXPECT_TRUE(contains(e, "no faces")) << e;
  EXPECT_TRUE(contains(refusal([&] { load(dir.write("nothing.off", "OFF\n0 0 0\n")); }), "no faces"));
  // Faces that are all degenerate leave nothing to render either.
  const std::string d = refusal([&] { load(dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")); });
  EXPECT_TRUE(contains(d, "degenerate")) << d;
}

TEST(MeshLoad, RefusesOutOfRangeIndices) {
  testing::TempDir dir;
  const std::string obj = refusal([&] { load(dir.write("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")); });
  EXPECT_TRUE(contains(obj, "face 1 refers to vertex index 8")) << obj;
  EXPECT_TRUE(contains(refusal([&] { load(dir.write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n")); }), "index -1"));
  const std::string off = refusal([&] { load(dir.write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")); });
  EXPECT_TRUE(contains(off, "vertex index 3")) << off;
  // Binary PLY: the index is in the bytes.
  PolygonSoup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.add_triangle(0, 1, 2);
  save(s, dir.file("b.ply"), true);
  std::ifstream in(dir.file("b.ply"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::int32_t bad = 7;
  std::memcpy(&bytes[bytes.size() - 4], &bad, 4);  // the last corner of the last face
  const std::string ply = refusal([&] { load(dir.write("bad.ply", bytes)); });
  EXPECT_TRUE(contains(ply, "vertex index 7")) << ply;
}

TEST(MeshLoad, RefusesNonFiniteCoordinates) {
  testing::TempDir dir;
  for (const char* v : {"nan", "inf", "-inf", "1e999"}) {
    SCOPED_TRACE(v);
    const std::string obj = std::string("v 0 0 0\nv ") + v + " 0 0\nv 0 1 0\nf 1 2 3\n";
    const std::string e = refusal([&] { load(dir.write("n.obj", obj)); });
    EXPECT_TRUE(contains(e, "line 2")) << e;
    EXPECT_TRUE(contains(e, "not a finite number")) << e;
    const std::string off = std::string("OFF\n3 1 0\n0 0 0\n") + v + " 0 0\n0 1 0\n3 0 1 2\n";
    EXPECT_TRUE(contains(refusal([&] { load(dir.write("n.off", off)); }), "not a finite number"));
    const std::string ply = std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                        "end_header\n0 0 0\n") + v + " 0 0\n0 1 0\n3 0 1 2\n";
    EXPECT_TRUE(contains(refusal([&] { load(dir.write("n.ply", ply)); }), "not a finite number"));
    const std::string stl = std::string("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex ") + v +
                            " 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
    EXPECT_TRUE(contains(refusal([&] { load(dir.write("n.stl", stl)); }), "not a finite number"));
  }
  // Binary files carry the NaN bits straight through the parser.
  PolygonSoup s;
  s.points = {{0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}, {0, 1, 0}};
  s.add_triangle(0, 1, 2);
  for (const char* name : {"n.stl", "n.ply", "n.om"}) {
    SCOPED_TRACE(name);
    save(s, dir.file(name), true);
    const std::string e = refusal([&] { load(dir.file(name)); });
    EXPECT_TRUE(contains(e, "non-finite")) << e;
  }
}

TEST(MeshLoad, DegenerateFacesAreDroppedAndCounted) {
  testing::TempDir dir;
  // A good triangle; a repeated corner (OpenMesh's OBJ reader drops it itself); a zero-area one.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\nf 1 2 4\n";
  const Mesh m = load(dir.write("d.obj", obj));
  EXPECT_EQ(m.report.faces, 1u);
  EXPECT_EQ(m.report.degenerate_dropped, 2u);
  EXPECT_EQ(m.report.unreferenced_vertices, 1u);
  EXPECT_EQ(m.positions.size(), 3u);
  EXPECT_TRUE(contains(m.report.summary(), "2 degenerate faces dropped"));
}

}  // namespace
}  // namespace ss::mesh
