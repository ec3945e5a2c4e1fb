// Cameras given by matrices (camera_matrices.hpp), checked against the framing path: a framed
// camera handed over as its matrices is the same camera and draws the same pixels, and a shifted
// frustum draws a crop of a wider view.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "ss/core/check.hpp"
#include "ss/mesh/generate.hpp"
#include "ss/render/camera_matrices.hpp"
#include "ss/render/renderer.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::render {
namespace {

Renderer& shared_renderer() {
  static Renderer r;
  return r;
}

const mesh::Mesh& knot() {
  static const mesh::Mesh m = [] {
    mesh::TorusKnotOptions k;
    k.segments = 128;
    k.sides = 12;
    return mesh::build(mesh::torus_knot(k));
  }();
  return m;
}

int count_differences(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::compare(a, b, diff, cv::CMP_NE);
  return cv::countNonZero(diff.reshape(1));
}

std::string refusal(const CameraMatrices& m) {
  try {
    camera_from_matrices(m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CameraMatrices, AFramedCameraHandedOverAsItsMatricesIsTheSameCamera) {
  const mesh::Sphere bounds = knot().bounding_sphere();
  struct View { double azimuth, elevation, roll; bool ortho; int width, height; };
  for (const View v : {View{0, 0, 0, false, 160, 120}, {37, 25, 0, false, 120, 160}, {-120, -40, 30, false, 150, 150},
                       {0, 0, 0, true, 160, 120}, {200, 60, -15, true, 131, 97}}) {
    SCOPED_TRACE("azimuth " + std::to_string(v.azimuth) + (v.ortho ? " ortho" : " perspective"));
    CameraOptions o;
    o.width = v.width;
    o.height = v.height;
    o.azimuth = v.azimuth;
    o.elevation = v.elevation;
    o.roll = v.roll;
    o.ortho = v.ortho;
    o.fov = 35;
    const Camera framed = frame(bounds, o);
    const Camera given = camera_from_matrices(matrices_of(framed));
    // The matrices are float: what is derived from them agrees to float precision.
    const double scale = bounds.radius + (framed.eye - framed.target).norm();
    EXPECT_EQ(given.width, framed.width);
    EXPECT_EQ(given.height, framed.height);
    EXPECT_EQ(given.ortho, framed.ortho);
    EXPECT_LT((given.eye - framed.eye).norm(), 1e-5 * scale);
    EXPECT_LT((given.right - framed.right).norm(), 1e-6);
    EXPECT_LT((given.up - framed.up).norm(), 1e-6);
    EXPECT_LT((given.back - framed.back).norm(), 1e-6);
    EXPECT_NEAR(given.near, framed.near, 1e-4 * framed.far);
    EXPECT_NEAR(given.far, framed.far, 1e-4 * framed.far);
    EXPECT_NEAR(given.focal, framed.focal, 1e-6 * framed.focal);
    EXPECT_LT(given.shift.norm(), 1e-4);
    EXPECT_TRUE(given.view == framed.view && given.projection == framed.projection);

    // OpenGL is handed the same floats: the same normals and mask to the bit, and depths that
    // differ only by the clip range's rounding.
    SurfaceMap surface_framed, surface_given;
    const GBuffer a = shared_renderer().render(knot(), framed, 10, surface_framed);
    const GBuffer b = shared_renderer().render(knot(), given, 10, surface_given);
    ASSERT_GT(cv::countNonZero(a.mask), 1000);
    EXPECT_EQ(count_differences(a.mask, b.mask), 0);
    EXPECT_EQ(count_differences(a.normals, b.normals), 0);
    EXPECT_EQ(count_differences(surface_framed.triangle, surface_given.triangle), 0);
    double depth_error = 0, barycentric_error = 0;
    for (int y = 0; y < a.mask.rows; ++y)
      for (int x = 0; x < a.mask.cols; ++x) {
        if (!a.mask.at<uchar>(y, x)) continue;
        depth_error = std::max(depth_error, double(std::abs(a.depth.at<float>(y, x) - b.depth.at<float>(y, x))));
        barycentric_error = std::max(barycentric_error, cv::norm(surface_framed.barycentric.at<cv::Vec2f>(y, x) -
                                                                 surface_given.barycentric.at<cv::Vec2f>(y, x)));
      }
    EXPECT_LT(depth_error, 1e-5 * framed.far);
    EXPECT_LT(barycentric_error, 1e-4);
  }
}

// The projection of `wide` for a window of width x height px whose top-left pixel is (left, top) of
// the wide image: the same focal length, the view axis moved by the window's offset.
CameraMatrices window_of(const Camera& wide, int left, int top, int width, int height) {
  CameraMatrices m = matrices_of(wide);
  m.width = width;
  m.height = height;
  // The wide image's axis point, in the window's pixels, less the window's centre.
  const double shift_x = (wide.width - 1) / 2.0 - left - (width - 1) / 2.0;
  const double shift_y = (wide.height - 1) / 2.0 - top - (height - 1) / 2.0;
  m.projection(0, 0) = wide.focal / (width / 2.0);
  m.projection(1, 1) = wide.focal / (height / 2.0);
  if (wide.ortho) {
    m.projection(0, 3) = shift_x / (width / 2.0);
    m.projection(1, 3) = -shift_y / (height / 2.0);
  } else {
    m.projection(0, 2) = -shift_x / (width / 2.0);
    m.projection(1, 2) = shift_y / (height / 2.0);
  }
  return m;
}

TEST(CameraMatrices, AShiftedFrustumDrawsACropOfAWiderView) {
  const mesh::Sphere bounds = knot().bounding_sphere();
  const int left = 30, top = 70, width = 160, height = 120;
  for (const bool ortho : {false, true}) {
    SCOPED_TRACE(ortho ? "ortho" : "perspective");
    CameraOptions o;
    o.width = 320;
    o.height = 240;
    o.azimuth = 20;
    o.elevation = 15;
    o.ortho = ortho;
    const Camera wide = frame(bounds, o);
    const Camera window = camera_from_matrices(window_of(wide, left, top, width, height));
    EXPECT_NEAR(window.shift.x(), 159.5 - left - 79.5, 1e-4);
    EXPECT_NEAR(window.shift.y(), 119.5 - top - 59.5, 1e-4);

    // project() and ray() follow the shift.
    for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.3, 0.2, 0.1), Eigen::Vector3d(-0.9, 0.5, 0.4), Eigen::Vector3d(1.1, -0.7, -0.2)}) {
      const Eigen::Vector2d p = window.project(w), q = wide.project(w) - Eigen::Vector2d(left, top);
      EXPECT_LT((p - q).norm(), 1e-3);
      const Eigen::Vector4d clip = window.projection.cast<double>() * window.view.cast<double>() * w.homogeneous();
      const double ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
      EXPECT_NEAR((ndc_x + 1) / 2 * width - 0.5, p.x(), 1e-3);
      EXPECT_NEAR((1 - ndc_y) / 2 * height - 0.5, p.y(), 1e-3);
    }
    for (const Eigen::Vector2d& px : {Eigen::Vector2d(0, 0), Eigen::Vector2d(159, 119), Eigen::Vector2d(40.5, 90.25)}) {
      const Ray r = window.ray(px.x(), px.y());
      EXPECT_LT((window.project(r.origin + 3.0 * r.direction) - px).norm(), 1e-4);  // axes from float matrices
    }

    // The window's render is the wide render's crop, but for pixel centres the rasteriser's
    // rounding puts on the other side of an edge.
    const GBuffer a = shared_renderer().render(knot(), wide, 0);
    const GBuffer b = shared_renderer().render(knot(), window, 0);
    const cv::Rect crop(left, top, width, height);
    const int inside = cv::countNonZero(b.mask);
    ASSERT_GT(inside, 1500);
    EXPECT_LE(count_differences(a.mask(crop), b.mask), 4);
    double worst = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (a.mask.at<uchar>(y + top, x + left) && b.mask.at<uchar>(y, x)) {
          worst = std::max(worst, cv::norm(a.normals.at<cv::Vec3f>(y + top, x + left) - b.normals.at<cv::Vec3f>(y, x)));
        }
      }
    EXPECT_LT(worst, 1e-4);
  }
}

TEST(CameraMatrices, WhatIsNotAPerspectiveOrOrthographicCameraIsRefused) {
  CameraOptions o;
  o.width = 160;
  o.height = 120;
  o.azimuth = 30;
  const CameraMatrices good = matrices_of(frame(knot().bounding_sphere(), o));
  ASSERT_EQ(refusal(good), "");
  o.ortho = true;
  ASSERT_EQ(refusal(matrices_of(frame(knot().bounding_sphere(), o))), "");

  const auto edited = [&](auto edit) {
    CameraMatrices m = good;
    edit(m);
    return refusal(m);
  };
  const auto names = [](const std::string& message, const std::string& what) {
    return message.find(what) != std::string::npos;
  };
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.width = 0; }), "camera size = 0x120"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.view.topLeftCorner<3, 3>() *= 2; }), "view rotation"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.view.row(0) *= -1; }), "a mirror"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.view(3, 0) = 0.5; }), "view bottom row"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.view(1, 3) = NAN; }), "view = a matrix with a non-finite entry"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.projection(3, 3) = 0.5; }), "projection bottom row"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.projection(0, 1) = 0.2; }), "no skew"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.projection(0, 3) = 0.2; }), "no constant shift (perspective)"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.projection(2, 0) = 0.2; }), "projection third row"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.projection(1, 1) *= 1.1; }), "square pixels"));
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.projection(0, 0) *= -1; }), "positive x and y scales"));
  // near = P23 / (P22 - 1) < 0 when the sign of P23 is turned.
  EXPECT_TRUE(names(edited([](CameraMatrices& m) { m.projection(2, 3) *= -1; }), "0 < near < far"));
}

TEST(CameraMatrices, TheFileGivesBackTheSameBits) {
  ss::testing::TempDir dir;
  CameraMatrices m;
  m.width = 160;
  m.height = 120;
  m.view << 0.6859206557273865, 0.7276763319969177, 0, -10.05, -0.3240135610103607, 0.3054208755493164,
      0.8953956365585327, -0.0, 0.6515582203865051, -0.6141703724861145, 0.4452872276306152, -11.24, 0, 0, 0, 1;
  m.projection << 2.777777671813965, 0, 0.1, 0, 0, 3.7037036418914795, -1.0 / 3, 0, 0, 0, -1.002002002002002,
      -0.20020020020020018, 0, 0, -1, 0;
  write_camera_matrices(dir.file("camera.json"), m);
  const CameraMatrices back = read_camera_matrices(dir.file("camera.json"));
  EXPECT_EQ(back.width, 160);
  EXPECT_EQ(back.height, 120);
  EXPECT_TRUE(back.view == m.view);
  EXPECT_TRUE(back.projection == m.projection);
  EXPECT_EQ(ss::testing::count_temporaries(dir.path()), 0);

  const auto refused = [&](const std::string& text) {
    const std::string path = dir.write("bad.json", text);
    try {
      read_camera_matrices(path);
    } catch (const ss::InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      return message;
    }
    return std::string();
  };
  const std::string rows = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
  EXPECT_NE(refused("{").find("not JSON"), std::string::npos);
  EXPECT_NE(refused("[1, 2]").find("a JSON object"), std::string::npos);
  EXPECT_NE(refused(R"({"width": 4, "height": 3, "view": )" + rows + "}").find("'projection'"), std::string::npos);
  EXPECT_NE(refused(R"({"width": 4.5, "height": 3, "view": )" + rows + R"(, "projection": )" + rows + "}").find("'width'"),
            std::string::npos);
  EXPECT_NE(refused(R"({"width": 4, "height": 3, "fov": 30, "view": )" + rows + R"(, "projection": )" + rows + "}").find("'fov'"),
            std::string::npos);
  EXPECT_NE(refused(R"({"width": 4, "height": 3, "view": [[1,0,0,0],[0,1,0,0],[0,0,1,0]], "projection": )" + rows + "}")
                .find("'view': expected 4 rows of 4 finite numbers"),
            std::string::npos);
  EXPECT_NE(refused(R"({"width": 4, "height": 3, "view": [[1,0,0,0],[0,1,0,0],[0,0,1,"a"],[0,0,0,1]], "projection": )" + rows + "}")
                .find("'view'"),
            std::string::npos);
  EXPECT_THROW(read_camera_matrices(dir.file("missing.json")), ss::InputError);
}

}  // namespace
}  // namespace ss::render
