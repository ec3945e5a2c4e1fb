// The generated meshes are closed, outward-facing and as large as documented.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "ss/mesh/generate.hpp"

namespace ss::mesh {
namespace {

// Volume enclosed by a closed, outward mesh (divergence theorem).
double volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    v += m.positions[t[0]].cast<double>().dot(m.positions[t[1]].cast<double>().cross(m.positions[t[2]].cast<double>()));
  }
  return v / 6;
}

TEST(MeshGenerate, SpheresAreClosedAndNearlyRound) {
  for (const Mesh& m : {build(icosphere(4)), build(uv_sphere(48, 96))}) {
    EXPECT_TRUE(m.report.closed);
    EXPECT_EQ(m.report.inverted_components_flipped, 0u);
    EXPECT_NEAR(volume(m), 4.0 / 3.0 * M_PI, 0.01 * 4.0 / 3.0 * M_PI);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      EXPECT_NEAR(m.positions[i].norm(), 1.0, 1e-6);
      EXPECT_GT(m.normals[i].dot(m.positions[i]), 0.999f);
    }
  }
  EXPECT_EQ(build(icosphere(4)).report.faces, 5120u);
  EXPECT_EQ(build(uv_sphere(48, 96)).report.faces, 2u * 96 * 47);
}

TEST(MeshGenerate, TorusKnotIsClosedWithTheDocumentedSize) {
  TorusKnotOptions o;
  o.segments = 300;
  o.sides = 12;
  const Mesh m = build(torus_knot(o));
  EXPECT_EQ(m.report.faces, 2u * 300 * 12);
  EXPECT_TRUE(m.report.closed);
  EXPECT_EQ(m.report.inverted_components_flipped, 0u);
  EXPECT_GT(volume(m), 0);
  o.q = 4;  // gcd(2, 4) = 2: the curve would run twice over itself
  EXPECT_THROW(torus_knot(o), std::invalid_argument);
}

}  // namespace
}  // namespace ss::mesh
