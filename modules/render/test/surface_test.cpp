// The surface map against the G-buffer drawn with it: each pixel's point lies on its pixel's ray,
// at the rasterised depth, inside its triangle; asking for it leaves the G-buffer's bytes alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ss/mesh/generate.hpp"
#include "ss/render/renderer.hpp"
#include "ss/render/surface.hpp"

namespace ss::render {
namespace {

void expect_consistent(const mesh::Mesh& m, const CameraOptions& o) {
  Renderer r;
  const Camera cam = frame(m.bounding_sphere(), o);
  const GBuffer plain = r.render(m, cam);
  const cv::Mat normals = plain.normals.clone(), mask = plain.mask.clone(), depth = plain.depth.clone();
  SurfaceMap s;
  const GBuffer gb = r.render(m, cam, kDefaultBand, s);
  EXPECT_EQ(cv::norm(gb.normals, normals, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(gb.mask, mask, cv::NORM_INF), 0);
  ASSERT_EQ(s.size(), gb.size());
  const double range = cam.far - cam.near;
  double worst_pixel = 0, worst_depth = 0, worst_outside = 0;
  int object = 0;
  for (int y = 0; y < gb.mask.rows; ++y) {
    for (int x = 0; x < gb.mask.cols; ++x) {
      const int tri = s.triangle.at<int>(y, x);
      ASSERT_EQ(tri >= 0, gb.mask.at<uchar>(y, x) != 0) << x << "," << y;
      if (tri < 0) continue;
      ++object;
      const Eigen::Vector3d p = surface_point(s, m, x, y);
      worst_pixel = std::max(worst_pixel, (cam.project(p) - Eigen::Vector2d(x, y)).norm());
      worst_depth = std::max(worst_depth, std::abs(cam.depth(p) - depth.at<float>(y, x)) / range);
      // On the triangle OpenGL drew there, within the rasteriser's fixed-point precision at its
      // edges: the point with its coordinates clamped into the triangle projects within 0.05 px.
      const cv::Vec2f b = s.barycentric.at<cv::Vec2f>(y, x);
      double b1 = std::max(0.0, double(b[0])), b2 = std::max(0.0, double(b[1]));
      if (b1 + b2 > 1) {
        const double sum = b1 + b2;
        b1 /= sum;
        b2 /= sum;
      }
      const auto& corner = m.triangles[std::size_t(tri)];
      const Eigen::Vector3d inside = (1 - b1 - b2) * m.positions[corner[0]].cast<double>() +
                                     b1 * m.positions[corner[1]].cast<double>() + b2 * m.positions[corner[2]].cast<double>();
      worst_outside = std::max(worst_outside, (cam.project(inside) - cam.project(p)).norm());
    }
  }
  EXPECT_GT(object, 1000);
  EXPECT_LT(worst_pixel, 1e-3);    // on the pixel centre's ray
  EXPECT_LT(worst_depth, 1e-4);    // where the rasteriser put the depth
  EXPECT_LT(worst_outside, 0.05);
  std::printf(
      "[ surface map ] worst off the ray %.2g px, depth off %.2g of the clip range, past the triangle %.2g px\n",
      worst_pixel, worst_depth, worst_outside);
  const cv::Mat points = surface_points(s, m);
  EXPECT_EQ(cv::countNonZero(points.reshape(1) == points.reshape(1)), 3 * object);  // NaN outside
}

TEST(SurfaceMap, PointsLieOnTheirRaysAtTheRasterisedDepth) {
  CameraOptions o;
  o.width = 240;
  o.height = 200;
  o.azimuth = 25;
  o.elevation = 15;
  const mesh::Mesh knot = mesh::build(mesh::torus_knot());  // closed: back faces culled
  expect_consistent(knot, o);
  o.ortho = true;
  expect_consistent(knot, o);
  mesh::PolygonSoup quad;  // open: both sides drawn
  quad.points = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0.3f}, {-1, 1, 0}};
  quad.add_face({0, 1, 2, 3});
  o.azimuth = 160;
  expect_consistent(mesh::build(quad), o);
}

TEST(SurfaceMap, BuffersAreReusedAndHeldCopiesKept) {
  const mesh::Mesh m = mesh::build(mesh::icosphere(3));
  Renderer r;
  CameraOptions o;
  o.width = o.height = 64;
  const Camera a = frame(m.bounding_sphere(), o);
  o.azimuth = 90;
  o.width = 80;
  const Camera b = frame(m.bounding_sphere(), o);
  SurfaceMap s;
  r.render(m, a, 0, s);
  const uchar* data = s.triangle.data;
  r.render(m, a, 0, s);
  EXPECT_EQ(s.triangle.data, data);  // the same buffer, written again
  const cv::Mat held = s.triangle, copy = s.triangle.clone();
  r.render(m, b, 0, s);
  EXPECT_EQ(s.size(), cv::Size(80, 64));
  EXPECT_EQ(cv::norm(held, copy, cv::NORM_INF), 0);  // a held result is never written to
  r.render(m, a, 0, s);
  EXPECT_EQ(cv::norm(s.triangle, copy, cv::NORM_INF), 0);  // and sizes can change back
}

}  // namespace
}  // namespace ss::render
