// Ray against triangle (Moller and Trumbore 1997), in double: the surface map's barycentric
// coordinates and the motion's depth test both use it.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "ss/mesh/mesh.hpp"
#include "ss/render/camera.hpp"

namespace ss::render::detail {

struct RayHit {
  double t = 0;        // origin + t * direction
  double b1 = 0, b2 = 0;  // barycentric coordinates of corners 1 and 2
  bool ok = false;     // false when the ray is parallel to the triangle's plane
};

// The ray's meeting point with the plane of triangle `tri`, as barycentric coordinates (inside the
// triangle when b1, b2 >= 0 and b1 + b2 <= 1).
inline RayHit intersect(const Ray& ray, const mesh::Mesh& mesh, std::uint32_t tri) {
  const auto& t = mesh.triangles[tri];
  const Eigen::Vector3d p0 = mesh.positions[t[0]].cast<double>(), p1 = mesh.positions[t[1]].cast<double>(),
                        p2 = mesh.positions[t[2]].cast<double>();
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  const Eigen::Vector3d p = ray.direction.cross(e2);
  const double det = e1.dot(p);
  RayHit hit;
  if (!(std::abs(det) > 1e-300)) return hit;
  const Eigen::Vector3d s = ray.origin - p0, q = s.cross(e1);
  hit.b1 = s.dot(p) / det;
  hit.b2 = ray.direction.dot(q) / det;
  hit.t = e2.dot(q) / det;
  hit.ok = std::isfinite(hit.b1) && std::isfinite(hit.b2) && std::isfinite(hit.t);
  return hit;
}

inline Eigen::Vector3d point_on(const mesh::Mesh& mesh, std::uint32_t tri, double b1, double b2) {
  const auto& t = mesh.triangles[tri];
  return (1 - b1 - b2) * mesh.positions[t[0]].cast<double>() + b1 * mesh.positions[t[1]].cast<double>() +
         b2 * mesh.positions[t[2]].cast<double>();
}

}  // namespace ss::render::detail
