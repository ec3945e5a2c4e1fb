#include "ss/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "ss/core/check.hpp"

namespace ss::render {

void CameraOptions::check() const {
  check_arg(width >= 1 && width <= 8192, "width", width, "1 to 8192 px");
  check_arg(height >= 1 && height <= 8192, "height", height, "1 to 8192 px");
  check_arg(std::isfinite(azimuth), "azimuth", azimuth, "a finite angle in degrees");
  check_arg(std::isfinite(elevation) && elevation >= -90 && elevation <= 90, "elevation", elevation, "degrees from -90 to 90");
  check_arg(std::isfinite(fov) && fov >= 1 && fov <= 150, "fov", fov, "degrees from 1 to 150");
  check_arg(std::isfinite(fill) && fill > 0 && fill <= 1, "fill", fill, "a fraction in (0, 1]");
  check_arg(std::isfinite(roll), "roll", roll, "a finite angle in degrees");
}

Eigen::Vector3d Camera::to_camera(const Eigen::Vector3d& w) const {
  const Eigen::Vector3d d = w - eye;
  return {d.dot(right), d.dot(up), d.dot(back)};
}

Eigen::Vector3d Camera::direction_to_camera(const Eigen::Vector3d& w) const {
  return {w.dot(right), w.dot(up), w.dot(back)};
}

Eigen::Vector2d Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = to_camera(world);
  const double sx = ortho ? c.x() : c.x() / -c.z(), sy = ortho ? c.y() : c.y() / -c.z();
  return {(width - 1) / 2.0 + shift.x() + focal * sx, (height - 1) / 2.0 + shift.y() - focal * sy};
}

Ray Camera::ray(double x, double y) const {
  const double sx = (x - (width - 1) / 2.0 - shift.x()) / focal, sy = ((height - 1) / 2.0 + shift.y() - y) / focal;
  if (ortho) return {eye + sx * right + sy * up, -back};
  return {eye, sx * right + sy * up - back};
}

Camera frame(const mesh::Sphere& bounds, const CameraOptions& o) {
  o.check();
  check_arg(std::isfinite(bounds.radius) && bounds.radius > 0 && bounds.center.allFinite(), "bounding sphere radius",
            bounds.radius, "a positive finite radius (a mesh with extent)");
  Camera cam;
  cam.width = o.width;
  cam.height = o.height;
  cam.ortho = o.ortho;
  const double az = o.azimuth * M_PI / 180, el = o.elevation * M_PI / 180;
  const double r = bounds.radius;
  cam.target = bounds.center.cast<double>();
  cam.back = Eigen::Vector3d(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  cam.right = Eigen::Vector3d(std::cos(az), 0, -std::sin(az));
  cam.up = cam.back.cross(cam.right);
  if (o.roll != 0) {  // turn the image axes clockwise, so that the picture turns counter-clockwise
    const double r = o.roll * M_PI / 180;
    const Eigen::Vector3d right = cam.right, up = cam.up;
    cam.right = std::cos(r) * right - std::sin(r) * up;
    cam.up = std::sin(r) * right + std::cos(r) * up;
  }

  const double half = std::min(o.width, o.height) / 2.0;  // px
  double dist;
  if (o.ortho) {
    dist = 3 * r;
    cam.focal = o.fill * half / r;
  } else {
    // The sphere's silhouette cone has half-angle asin(r / d); its image radius is f * tan of it.
    const double t = o.fill * std::tan(o.fov * M_PI / 360);
    dist = r / std::sin(std::atan(t));
    cam.focal = half / std::tan(o.fov * M_PI / 360);
  }
  cam.eye = cam.target + dist * cam.back;
  cam.near = std::max(dist - 1.01 * r, 1e-3 * r);
  cam.far = dist + 1.01 * r;

  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = cam.right.transpose();
  view.block<1, 3>(1, 0) = cam.up.transpose();
  view.block<1, 3>(2, 0) = cam.back.transpose();
  view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * cam.eye;

  // Clip x = focal * sx / (W / 2), with pixel centres (W - 1) / 2 + focal * sx as in project().
  const double n = cam.near, f = cam.far;
  const double ax = cam.focal / (o.width / 2.0), ay = cam.focal / (o.height / 2.0);
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  if (o.ortho) {
    proj(0, 0) = ax;
    proj(1, 1) = ay;
    proj(2, 2) = -2 / (f - n);
    proj(2, 3) = -(f + n) / (f - n);
    proj(3, 3) = 1;
  } else {
    proj(0, 0) = ax;
    proj(1, 1) = ay;
    proj(2, 2) = -(f + n) / (f - n);
    proj(2, 3) = -2 * f * n / (f - n);
    proj(3, 2) = -1;
  }
  cam.view = view.cast<float>();
  cam.projection = proj.cast<float>();
  return cam;
}

}  // namespace ss::render
