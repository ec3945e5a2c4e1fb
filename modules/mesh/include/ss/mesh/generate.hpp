// Meshes made by code: test fixtures, benchmark inputs and the bundled torus knot.
// Every generator returns counter-clockwise (outward-facing) polygons; pass them to ss::mesh::build.
#pragma once

#include <Eigen/Core>

#include "ss/mesh/mesh.hpp"

namespace ss::mesh {

// Subdivided icosahedron with every vertex on the sphere: 20 * 4^subdivisions triangles.
// subdivisions in [0, 9].
PolygonSoup icosphere(int subdivisions, double radius = 1.0);

// Latitude-longitude sphere: `stacks` bands from pole to pole, `slices` around the y axis;
// 2 * slices * (stacks - 1) triangles. stacks >= 2, slices >= 3.
PolygonSoup uv_sphere(int stacks, int slices, double radius = 1.0);

// Axis-aligned box centred at the origin: 8 shared vertices and 6 quads.
PolygonSoup box(const Eigen::Vector3d& half_extent = Eigen::Vector3d::Ones());

// A (p, q) torus knot swept by a circular tube: `segments` steps along the curve and `sides`
// around the tube, 2 * segments * sides triangles, closed and manifold. The curve lies on a torus
// of radii `major` and `minor` about the z axis (so the default camera sees the knot face on);
// gcd(p, q) must be 1.
struct TorusKnotOptions {
  int p = 2, q = 3;
  int segments = 512;
  int sides = 32;
  double major = 1.0;
  double minor = 0.4;
  double tube = 0.16;
  void check() const;
};
PolygonSoup torus_knot(const TorusKnotOptions& options = {});

}  // namespace ss::mesh
