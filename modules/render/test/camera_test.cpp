#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "ss/render/camera.hpp"

namespace ss::render {
namespace {

TEST(Camera, OptionsAreChecked) {
  EXPECT_NO_THROW(CameraOptions{}.check());
  auto refused = [](auto edit) {
    CameraOptions o;
    edit(o);
    try {
      o.check();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused([](CameraOptions& o) { o.width = 0; }).find("width = 0"), std::string::npos);
  EXPECT_NE(refused([](CameraOptions& o) { o.height = 9000; }).find("height"), std::string::npos);
  EXPECT_NE(refused([](CameraOptions& o) { o.elevation = 91; }).find("elevation"), std::string::npos);
  EXPECT_NE(refused([](CameraOptions& o) { o.azimuth = std::nan(""); }).find("azimuth"), std::string::npos);
  EXPECT_NE(refused([](CameraOptions& o) { o.fov = 0; }).find("fov"), std::string::npos);
  EXPECT_NE(refused([](CameraOptions& o) { o.fov = 170; }).find("fov"), std::string::npos);
  EXPECT_NE(refused([](CameraOptions& o) { o.fill = 0; }).find("fill"), std::string::npos);
  EXPECT_THROW(frame(mesh::Sphere{}, CameraOptions{}), std::invalid_argument);  // zero radius
}

TEST(Camera, DefaultLooksDownMinusZWithWorldAxes) {
  mesh::Sphere s;
  s.center = {1, 2, 3};
  s.radius = 2;
  const Camera c = frame(s, CameraOptions{});
  EXPECT_NEAR((c.right - Eigen::Vector3d(1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((c.up - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((c.back - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-12);
  EXPECT_GT(c.eye.z(), 3 + 2);
  // The centre projects to the image centre; the sphere's edge seen along the x axis... its
  // tangent ray, at fill * 400 px from it.
  const Eigen::Vector2d p = c.project(Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(p.x(), 399.5, 1e-9);
  EXPECT_NEAR(p.y(), 399.5, 1e-9);
  EXPECT_GT(c.near, 0);
  EXPECT_LT(c.near, (c.eye - s.center.cast<double>()).norm() - 2);
  EXPECT_GT(c.far, (c.eye - s.center.cast<double>()).norm() + 2);
}

TEST(Camera, MatricesAgreeWithProject) {
  mesh::Sphere s;
  s.center = {0.5f, -1, 2};
  s.radius = 1.5f;
  for (bool ortho : {false, true}) {
    CameraOptions o;
    o.width = 640;
    o.height = 360;
    o.azimuth = 123;
    o.elevation = -33;
    o.ortho = ortho;
    o.roll = ortho ? 0 : 25;
    const Camera c = frame(s, o);
    for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.5, -1, 2), Eigen::Vector3d(1.2, -0.3, 2.4), Eigen::Vector3d(-0.4, -1.9, 1.1)}) {
      const Eigen::Vector4d clip = c.projection.cast<double>() * c.view.cast<double>() * w.homogeneous();
      const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
      const double px = (ndc.x() + 1) / 2 * o.width - 0.5, py = (1 - ndc.y()) / 2 * o.height - 0.5;
      const Eigen::Vector2d p = c.project(w);
      EXPECT_NEAR(px, p.x(), 1e-3);
      EXPECT_NEAR(py, p.y(), 1e-3);
      EXPECT_GT(ndc.z(), -1);
      EXPECT_LT(ndc.z(), 1);
    }
  }
}

TEST(Camera, RollTurnsThePictureCounterClockwise) {
  mesh::Sphere s;
  s.radius = 1;
  CameraOptions o;
  o.width = o.height = 101;
  o.ortho = true;
  const Eigen::Vector2d plain = frame(s, o).project({1, 0, 0});  // right of the centre
  o.roll = 90;
  const Camera c = frame(s, o);
  const Eigen::Vector2d turned = c.project({1, 0, 0});  // above it
  EXPECT_NEAR(turned.x(), 50, 1e-9);
  EXPECT_NEAR(turned.y(), 50 - (plain.x() - 50), 1e-9);
  EXPECT_NEAR(c.right.cross(c.up).dot(c.back), 1, 1e-12);  // still a right-handed frame
  o.roll = std::nan("");
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace ss::render
