// The camera of camera.hpp's description, derived again for the tests: a view of a bounding sphere
// by azimuth, elevation, fill and fov, with its own projection and pixel rays.
#pragma once

#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "ss/render/camera.hpp"

namespace ss::render::testing {

struct ViewByHand {
  Eigen::Vector3d centre, back, right, up, eye;
  double scale = 0;  // ortho: px per world unit; perspective: the focal length in px
  double cx = 0, cy = 0;
  bool ortho = false;

  ViewByHand(const mesh::Sphere& bounds, const CameraOptions& o) : ortho(o.ortho) {
    const double a = o.azimuth * M_PI / 180, e = o.elevation * M_PI / 180, r = bounds.radius;
    const double half = std::min(o.width, o.height) / 2.0;
    centre = bounds.center.cast<double>();
    back = {std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)};
    right = {std::cos(a), 0, -std::sin(a)};
    up = back.cross(right);
    const double t = o.fill * std::tan(o.fov / 2 * M_PI / 180);
    eye = centre + (ortho ? 3 * r : r / std::sin(std::atan(t))) * back;
    scale = ortho ? o.fill * half / r : half / std::tan(o.fov / 2 * M_PI / 180);
    cx = (o.width - 1) / 2.0;
    cy = (o.height - 1) / 2.0;
  }

  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - eye;
    const double z = ortho ? 1 : -d.dot(back);
    return {cx + scale * d.dot(right) / z, cy - scale * d.dot(up) / z};
  }
  // Origin and unit direction of the ray through pixel (x, y).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> ray(double x, double y) const {
    const double sx = (x - cx) / scale, sy = (cy - y) / scale;
    if (ortho) return {eye + sx * right + sy * up, -back};
    return {eye, (sx * right + sy * up - back).normalized()};
  }
  // Whether a point with outward normal n faces this view.
  bool faces(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
    return n.dot(ortho ? back : Eigen::Vector3d(eye - p)) > 0;
  }
};

// Distance along a unit ray to a sphere, if it meets it.
inline std::optional<double> hit_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - r * r);
  if (disc < 0) return std::nullopt;
  return -b - std::sqrt(disc);
}

// Distance along a ray to an axis-aligned box (the slab method), if it meets it from outside.
inline std::optional<double> hit_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                                     const Eigen::Vector3d& hi) {
  double t0 = -1e300, t1 = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < lo[k] || o[k] > hi[k]) return std::nullopt;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t1 < 0) return std::nullopt;
  return t0;
}

}  // namespace ss::render::testing
