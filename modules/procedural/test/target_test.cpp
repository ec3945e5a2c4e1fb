#include "ss/procedural/target.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "ss/procedural/style.hpp"

namespace ss::procedural {
namespace {

using ::testing::HasSubstr;

double angle_between(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::acos(std::clamp(a.dot(b) / (cv::norm(a) * cv::norm(b)), -1.0, 1.0));
}

// The plain formulas, written again here: signed distances of the torus (ring in the xy plane,
// axis z) and the capsule (segment along y), and the ray-march that finds where a ray first enters.
double torus_sdf(const cv::Vec3d& p, double R, double r) { return std::hypot(std::hypot(p[0], p[1]) - R, p[2]) - r; }
double capsule_sdf(const cv::Vec3d& p, double h, double r) {
  return cv::norm(p - cv::Vec3d(0, std::max(-h, std::min(h, p[1])), 0)) - r;
}

template <class F>
cv::Vec3d numeric_gradient(F f, const cv::Vec3d& p) {
  const double e = 1e-4;
  return {(f(p + cv::Vec3d(e, 0, 0)) - f(p - cv::Vec3d(e, 0, 0))) / (2 * e),
          (f(p + cv::Vec3d(0, e, 0)) - f(p - cv::Vec3d(0, e, 0))) / (2 * e),
          (f(p + cv::Vec3d(0, 0, e)) - f(p - cv::Vec3d(0, 0, e))) / (2 * e)};
}

TEST(ProceduralTarget, SphereNormalsAndMaskAreTheFormula) {
  TargetOptions o;
  o.width = 91;
  o.height = 71;
  o.cx = 40.25;
  o.cy = 33.5;
  o.radius = 27.3;
  const GBuffer gb = analytic_target(o);
  EXPECT_NO_THROW(gb.check());
  double worst = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const double X = x - o.cx, Y = o.cy - y, rr = X * X + Y * Y;
      ASSERT_EQ(gb.mask.at<std::uint8_t>(y, x) != 0, rr <= o.radius * o.radius) << x << "," << y;
      if (rr > o.radius * o.radius) continue;
      const cv::Vec3d n(X / o.radius, Y / o.radius, std::sqrt(o.radius * o.radius - rr) / o.radius);
      worst = std::max(worst, cv::norm(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)) - n));
    }
  EXPECT_LT(worst, 1e-6);
  // sphere_gbuffer is the same sphere centred in a square image.
  const GBuffer s = sphere_gbuffer(65, 20, 5);     // centre (32, 32)
  EXPECT_TRUE(s.mask.at<std::uint8_t>(32, 52));   // X = 20: on the rim
  EXPECT_FALSE(s.mask.at<std::uint8_t>(32, 53));
  EXPECT_EQ(s.band, 5);
}

TEST(ProceduralTarget, RotatedEllipsoidIsTheFrontRootOfItsQuadric) {
  TargetOptions o;
  o.shape = Shape::Ellipsoid;
  o.width = 120;
  o.height = 100;
  o.axes = {50, 30, 20};
  o.rotation = {30, -40, 15};
  const GBuffer gb = analytic_target(o);
  const cv::Matx33d Rt = rotation_matrix(o.rotation).t();
  const double cx = (o.width - 1) / 2.0, cy = (o.height - 1) / 2.0;
  double worst_n = 0, d_min = 1e9, d_max = -1e9;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      // Points (X, Y, z) with q = R^T (X, Y, z) on the ellipsoid: a quadratic in z.
      const double X = x - cx, Y = cy - y;
      const cv::Vec3d base = Rt * cv::Vec3d(X, Y, 0), dz = Rt * cv::Vec3d(0, 0, 1);
      double A = 0, B = 0, C = -1;
      for (int i = 0; i < 3; ++i) {
        const double a2 = o.axes[i] * o.axes[i];
        A += dz[i] * dz[i] / a2, B += 2 * base[i] * dz[i] / a2, C += base[i] * base[i] / a2;
      }
      const double disc = B * B - 4 * A * C;
      ASSERT_EQ(gb.mask.at<std::uint8_t>(y, x) != 0, disc >= 0) << x << "," << y << " disc " << disc;
      if (disc < 0) continue;
      const double z = (-B + std::sqrt(disc)) / (2 * A);  // nearest the viewer: largest z
      const cv::Vec3d q = base + dz * z;
      const cv::Vec3d n = rotation_matrix(o.rotation) *
                          cv::Vec3d(q[0] / (o.axes[0] * o.axes[0]), q[1] / (o.axes[1] * o.axes[1]), q[2] / (o.axes[2] * o.axes[2]));
      worst_n = std::max(worst_n, angle_between(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), n));
      const double D = gb.depth.at<float>(y, x) + z;  // depth = D - z: the same D everywhere
      d_min = std::min(d_min, D), d_max = std::max(d_max, D);
    }
  EXPECT_LT(worst_n, 1e-5);
  EXPECT_LT(d_max - d_min, 1e-3);
}

TEST(ProceduralTarget, TorusHitsAreOnTheSurfaceFirstAndNormalsAreItsGradient) {
  TargetOptions o;
  o.shape = Shape::Torus;
  o.width = o.height = 110;
  o.radius = 32;
  o.minor_radius = 13;
  o.rotation = {55, 10, 20};
  const GBuffer gb = analytic_target(o);
  const cv::Matx33d R = rotation_matrix(o.rotation), Rt = R.t();
  const double c = (o.width - 1) / 2.0, D = o.radius + o.minor_radius + 1;  // the documented camera plane
  const auto f = [&](const cv::Vec3d& p) { return torus_sdf(p, o.radius, o.minor_radius); };
  double worst_n = 0, worst_sdf = 0, deepest_miss = 0;
  int hits = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const double X = x - c, Y = c - y;
      if (gb.mask.at<std::uint8_t>(y, x)) {
        ++hits;
        const double z = D - gb.depth.at<float>(y, x);
        const cv::Vec3d q = Rt * cv::Vec3d(X, Y, z);
        worst_sdf = std::max(worst_sdf, std::abs(f(q)));
        worst_n = std::max(worst_n, angle_between(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), R * numeric_gradient(f, q)));
        // Nothing of the torus lies between the camera and the hit.
        for (double zz = D; zz > z + 0.05; zz -= 0.05) ASSERT_GT(f(Rt * cv::Vec3d(X, Y, zz)), -1e-6) << x << "," << y;
      } else {
        // A missed ray never enters the torus.
        for (double zz = D; zz > -D; zz -= 0.05) deepest_miss = std::min(deepest_miss, f(Rt * cv::Vec3d(X, Y, zz)));
      }
    }
  EXPECT_GT(hits, 2000);
  EXPECT_LT(worst_sdf, 1e-3);
  EXPECT_LT(worst_n, 1e-4);
  EXPECT_GT(deepest_miss, -1e-3);
}

TEST(ProceduralTarget, CapsuleAndBlobNormalsAreTheGradientOfTheirDistance) {
  TargetOptions cap;
  cap.shape = Shape::Capsule;
  cap.width = 90;
  cap.height = 120;
  cap.radius = 18;
  cap.half_length = 30;
  cap.rotation = {20, 0, 35};
  TargetOptions blob;
  blob.shape = Shape::Blob;
  blob.width = blob.height = 120;
  blob.spheres = {{-20, -8, 0, 22}, {22, -5, 4, 18}, {2, 24, -6, 16}};
  blob.smoothness = 10;
  blob.rotation = {10, 25, 0};
  const auto blob_sdf = [&](const cv::Vec3d& p) {  // polynomial smooth minimum, folded in order
    double d = std::numeric_limits<double>::infinity();
    for (const cv::Vec4d& s : blob.spheres) {
      const double b = cv::norm(p - cv::Vec3d(s[0], s[1], s[2])) - s[3];
      if (!std::isfinite(d)) {
        d = b;
        continue;
      }
      const double k = blob.smoothness, h = std::clamp(0.5 + 0.5 * (b - d) / k, 0.0, 1.0);
      d = b * (1 - h) + d * h - k * h * (1 - h);
    }
    return d;
  };
  for (int which = 0; which < 2; ++which) {
    const TargetOptions& o = which == 0 ? cap : blob;
    const GBuffer gb = analytic_target(o);
    EXPECT_NO_THROW(gb.check());
    const cv::Matx33d R = rotation_matrix(o.rotation), Rt = R.t();
    double bound = o.half_length + o.radius;
    if (which == 1) {
      bound = 0;
      for (const cv::Vec4d& s : o.spheres) bound = std::max(bound, cv::norm(cv::Vec3d(s[0], s[1], s[2])) + s[3]);
      bound += o.smoothness;
    }
    const double D = bound + 1;
    const auto f = [&](const cv::Vec3d& p) { return which == 0 ? capsule_sdf(p, o.half_length, o.radius) : blob_sdf(p); };
    double worst_n = 0, worst_sdf = 0;
    int hits = 0;
    for (int y = 0; y < o.height; ++y)
      for (int x = 0; x < o.width; ++x) {
        if (!gb.mask.at<std::uint8_t>(y, x)) continue;
        ++hits;
        const cv::Vec3d q = Rt * cv::Vec3d(x - (o.width - 1) / 2.0, (o.height - 1) / 2.0 - y, D - gb.depth.at<float>(y, x));
        worst_sdf = std::max(worst_sdf, std::abs(f(q)));
        worst_n = std::max(worst_n, angle_between(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), R * numeric_gradient(f, q)));
      }
    EXPECT_GT(hits, 2000) << which;
    EXPECT_LT(worst_sdf, 1e-3) << which;
    EXPECT_LT(worst_n, 1e-4) << which;
  }
}

TEST(ProceduralTarget, RotationIsProperAndInTheDocumentedOrder) {
  const cv::Matx33d R = rotation_matrix({30, -50, 70});
  const cv::Matx33d I = R * R.t();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(I(i, j), i == j ? 1.0 : 0.0, 1e-12);
  EXPECT_NEAR(cv::determinant(R), 1.0, 1e-12);
  const cv::Vec3d y_to_z = rotation_matrix({90, 0, 0}) * cv::Vec3d(0, 1, 0);
  EXPECT_NEAR(y_to_z[2], 1.0, 1e-12);
  // Rz after Rx: x about x stays x, then about z by 90 goes to y.
  const cv::Vec3d v = rotation_matrix({90, 0, 90}) * cv::Vec3d(1, 0, 0);
  EXPECT_NEAR(v[1], 1.0, 1e-12);
}

TEST(ProceduralTarget, OptionsRefuseNonsense) {
  const auto refused = [](auto edit, const char* field) {
    TargetOptions o;
    o.width = o.height = 64;
    o.radius = 20;
    o.minor_radius = 5;
    edit(o);
    try {
      analytic_target(o);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(field));
    }
  };
  refused([](TargetOptions& o) { o.width = 0; }, "width");
  refused([](TargetOptions& o) { o.radius = -3; }, "radius");
  refused([](TargetOptions& o) { o.shape = Shape::Torus; o.minor_radius = 25; }, "minor_radius");
  refused([](TargetOptions& o) { o.shape = Shape::Ellipsoid; o.axes = {10, 0, 10}; }, "axes");
  refused([](TargetOptions& o) { o.shape = Shape::Blob; o.spheres.clear(); }, "spheres");
  refused([](TargetOptions& o) { o.shape = Shape::Capsule; o.half_length = -1; }, "half_length");
  refused([](TargetOptions& o) { o.band = 300; }, "band");
  refused([](TargetOptions& o) { o.rotation[1] = std::nan(""); }, "rotation");
  refused([](TargetOptions& o) { o.cx = 5000; }, "target");  // misses the image
  EXPECT_EQ(parse_shape("torus"), Shape::Torus);
  EXPECT_THROW(parse_shape("cube"), std::invalid_argument);
}

TEST(ProceduralTarget, DefaultScenesAreLargeInsideTheImageAndHaveTheirBand) {
  for (Shape shape : {Shape::Sphere, Shape::Ellipsoid, Shape::Capsule, Shape::Blob}) {
    TargetOptions o;  // defaults: 800 x 800, for the experiments
    o.shape = shape;
    o.rotation = {60, 0, 20};
    const cv::Rect box = cv::boundingRect(analytic_target(o).mask);
    EXPECT_GE(std::min(box.width, box.height), 300) << to_string(shape);
    EXPECT_GT(box.x, kDefaultBand) << to_string(shape);
    EXPECT_GT(box.y, kDefaultBand) << to_string(shape);
    EXPECT_LT(box.br().x, 800 - kDefaultBand) << to_string(shape);
    EXPECT_LT(box.br().y, 800 - kDefaultBand) << to_string(shape);
  }
  TargetOptions o;
  o.shape = Shape::Torus;
  o.rotation = {60, 0, 20};
  const GBuffer gb = analytic_target(o);
  cv::Rect box = cv::boundingRect(gb.mask);
  EXPECT_GE(std::max(box.width, box.height), 300);
  EXPECT_EQ(gb.band, kDefaultBand);
  EXPECT_NO_THROW(gb.check());
  int band = 0;
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x) band += gb.in_band(x, y);
  EXPECT_GT(band, 2 * box.width * kDefaultBand);
}

}  // namespace
}  // namespace ss::procedural
