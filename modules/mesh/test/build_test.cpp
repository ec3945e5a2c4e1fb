// Building a mesh from polygons: welding, normals, creases, edge counts and orientation.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "ss/core/check.hpp"
#include "ss/mesh/generate.hpp"
#include "ss/mesh/mesh.hpp"

namespace ss::mesh {
namespace {

// The box with every face's four corners its own vertices, as files with per-face normals have it.
PolygonSoup split_box() {
  const PolygonSoup b = box();
  PolygonSoup s;
  std::size_t k = 0;
  for (std::uint32_t n : b.face_sizes) {
    const auto base = std::int64_t(s.points.size());
    for (std::uint32_t j = 0; j < n; ++j) s.points.push_back(b.points[std::size_t(b.face_indices[k + j])]);
    s.add_face({base, base + 1, base + 2, base + 3});
    k += n;
  }
  return s;
}

TEST(MeshBuild, WeldingJoinsSplitSeams) {
  const Mesh apart = build(split_box());
  EXPECT_EQ(apart.report.vertices, 24u);
  EXPECT_EQ(apart.report.boundary_edges, 24u);
  EXPECT_FALSE(apart.report.closed);
  LoadOptions weld;
  weld.weld = true;
  const Mesh joined = build(split_box(), weld);
  EXPECT_EQ(joined.report.vertices, 8u);
  EXPECT_EQ(joined.report.welded_vertices, 16u);
  EXPECT_EQ(joined.report.boundary_edges, 0u);
  EXPECT_TRUE(joined.report.closed);
  // Within the tolerance (a fraction of the diagonal) points merge; beyond it they stay apart.
  PolygonSoup near = split_box();
  near.points[0] += Eigen::Vector3f(1e-7f, 0, 0);
  EXPECT_EQ(build(near, weld).report.vertices, 8u);
  near.points[0] += Eigen::Vector3f(1e-3f, 0, 0);
  EXPECT_EQ(build(near, weld).report.vertices, 9u);
}

TEST(MeshBuild, AngleWeightedNormalsAtABoxCorner) {
  const Mesh m = build(box());
  // Each corner touches three faces at right angles: the normal is the diagonal.
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const Eigen::Vector3f want = m.positions[i].normalized();
    EXPECT_NEAR(m.normals[i].dot(want), 1.0, 1e-6) << i;
  }
}

TEST(MeshBuild, AngleAndAreaWeightingDiffer) {
  // A vertex shared by a large face (in z = 0) and a small, steep one.
  PolygonSoup s;
  s.points = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, -1, 0}, {0, 0, 1}};
  s.add_triangle(0, 1, 2);  // normal +z, area 8, angle 90 at vertex 0
  s.add_triangle(0, 3, 4);  // normal +x... (0,-1,0) x (0,0,1) = (-1, 0, 0): normal -x, area 0.5, angle 90
  LoadOptions area;
  area.normals = NormalMode::Area;
  const Mesh a = build(s), b = build(s, area);
  const Eigen::Vector3f na = a.normals[0], nb = b.normals[0];
  EXPECT_NEAR(na.dot(Eigen::Vector3f(-1, 0, 1).normalized()), 1.0, 1e-6);  // equal angles: halfway
  EXPECT_NEAR(nb.dot(Eigen::Vector3f(-0.5f, 0, 8).normalized()), 1.0, 1e-6);  // by area: 8 to 0.5
}

TEST(MeshBuild, FaceNormalsAndCreasesSplitSharpEdges) {
  LoadOptions face;
  face.normals = NormalMode::Face;
  const Mesh flat = build(box(), face);
  EXPECT_EQ(flat.positions.size(), 36u);
  LoadOptions crease;
  crease.crease_angle_deg = 60;  // the box's edges are 90 degrees: all sharp
  const Mesh creased = build(box(), crease);
  EXPECT_EQ(creased.positions.size(), 24u);  // four corners per face, shared by its two triangles
  for (const Mesh* m : {&flat, &creased}) {
    for (const auto& t : m->triangles) {
      const Eigen::Vector3f fn = (m->positions[t[1]] - m->positions[t[0]]).cross(m->positions[t[2]] - m->positions[t[0]]).normalized();
      for (std::uint32_t v : t) EXPECT_NEAR(m->normals[v].dot(fn), 1.0, 1e-6);
    }
  }
  // A crease angle above 90 keeps the box smooth.
  crease.crease_angle_deg = 120;
  EXPECT_EQ(build(box(), crease).positions.size(), 8u);
  // On a fine sphere no edge is sharp at 30 degrees: the same vertices and normals as without.
  crease.crease_angle_deg = 30;
  const Mesh smooth = build(icosphere(3)), kept = build(icosphere(3), crease);
  ASSERT_EQ(kept.positions.size(), smooth.positions.size());
  ASSERT_EQ(kept.triangles.size(), smooth.triangles.size());
  for (std::size_t t = 0; t < kept.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT((kept.normals[kept.triangles[t][k]] - smooth.normals[smooth.triangles[t][k]]).norm(), 1e-6);
    }
  }
}

TEST(MeshBuild, CountsBoundaryNonManifoldAndMisorientedEdges) {
  PolygonSoup fan;  // three triangles on one edge (0, 1)
  fan.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fan.add_triangle(0, 1, 2);
  fan.add_triangle(1, 0, 3);
  fan.add_triangle(0, 1, 4);
  const MeshReport r = build(fan).report;
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  EXPECT_EQ(r.boundary_edges, 6u);
  EXPECT_FALSE(r.closed);
  PolygonSoup twisted;  // two triangles running their shared edge the same way
  twisted.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  twisted.add_triangle(0, 1, 2);
  twisted.add_triangle(0, 1, 3);
  EXPECT_EQ(build(twisted).report.misoriented_edges, 1u);
}

TEST(MeshBuild, InsideOutClosedPartsAreTurnedOutward) {
  PolygonSoup s = icosphere(1);
  PolygonSoup inverted;
  inverted.points = s.points;
  for (std::size_t f = 0; f < s.face_count(); ++f) {
    inverted.add_triangle(s.face_indices[3 * f], s.face_indices[3 * f + 2], s.face_indices[3 * f + 1]);
  }
  PolygonSoup both = s;
  both.append(inverted, Eigen::Vector3f(3, 0, 0));
  const Mesh m = build(both);
  EXPECT_TRUE(m.report.closed);
  EXPECT_EQ(m.report.inverted_components_flipped, 1u);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const Eigen::Vector3f centre = m.positions[i].x() > 1.5f ? Eigen::Vector3f(3, 0, 0) : Eigen::Vector3f::Zero();
    EXPECT_GT(m.normals[i].dot(m.positions[i] - centre), 0.9f) << i;
  }
}

TEST(MeshBuild, RefusesBadArraysAndOptions) {
  PolygonSoup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(build(s), InputError);  // no faces
  s.add_triangle(0, 1, 3);
  EXPECT_THROW(build(s), InputError);  // out of range
  s.face_indices.back() = 2;
  s.points[1].y() = std::nanf("");
  EXPECT_THROW(build(s), InputError);  // non-finite
  s.points[1].y() = 0;
  EXPECT_NO_THROW(build(s));
  LoadOptions o;
  o.crease_angle_deg = 0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o.crease_angle_deg = 200;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.weld_tolerance = -1;
  EXPECT_THROW(build(s, o), std::invalid_argument);
  EXPECT_EQ(parse_normal_mode("area"), NormalMode::Area);
  EXPECT_THROW(parse_normal_mode("smooth"), std::invalid_argument);
  Mesh m = build(s);
  EXPECT_NO_THROW(m.check());
  m.triangles[0][2] = 5;
  EXPECT_THROW(m.check(), std::invalid_argument);
}

}  // namespace
}  // namespace ss::mesh
