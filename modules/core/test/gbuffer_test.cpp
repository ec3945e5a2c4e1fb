#include "ss/core/gbuffer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/rng.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss {
namespace {

// An orthographic sphere of radius r centred in a w x w image.
void analytic_sphere(int w, double r, cv::Mat& normals, cv::Mat& mask) {
  normals = cv::Mat(w, w, CV_32FC3, cv::Scalar(0, 0, 0));
  mask = cv::Mat(w, w, CV_8UC1, cv::Scalar(0));
  const double c = (w - 1) / 2.0;
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      const double nx = (x - c) / r, ny = -(y - c) / r, rr = nx * nx + ny * ny;
      if (rr >= 1.0) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(nx), float(ny), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  }
}

TEST(GBuffer, BandMatchesBruteForceNearestObjectPixel) {
  cv::Mat mask(40, 50, CV_8UC1, cv::Scalar(0));
  Rng rng(1);
  for (int i = 0; i < 30; ++i) mask.at<uchar>(int(rng.below(40)), int(rng.below(50))) = 255;
  GBuffer gb;
  gb.mask = mask;
  compute_silhouette_band(gb, 6);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 50; ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int v = 0; v < 40; ++v)
        for (int u = 0; u < 50; ++u)
          if (mask.at<uchar>(v, u)) best = std::min(best, std::hypot(u - x, v - y));
      const float d = gb.band_distance.at<float>(y, x);
      if (best <= 6.0 + 1e-4) {
        EXPECT_NEAR(d, best, 1e-4) << x << "," << y;
        const cv::Vec2i s = gb.nearest.at<cv::Vec2i>(y, x);
        if (best > 0) {
          EXPECT_NEAR(std::hypot(s[0] - x, s[1] - y), best, 1e-4);
          EXPECT_TRUE(mask.at<uchar>(s[1], s[0]));
        } else {
          EXPECT_EQ(s[0], -1);
        }
      } else {
        EXPECT_TRUE(std::isinf(d));
        EXPECT_EQ(gb.nearest.at<cv::Vec2i>(y, x)[0], -1);
      }
    }
  }
}

// The plain search the fast one must match pixel for pixel: every offset of the disc, nearest
// first in a stable order, for every background pixel.
void reference_band(const cv::Mat& mask, int band, cv::Mat& nearest, cv::Mat& distance) {
  struct Off { int dx, dy; float d; };
  std::vector<Off> off;
  for (int dy = -band; dy <= band; ++dy)
    for (int dx = -band; dx <= band; ++dx) {
      const float d = std::sqrt(float(dx * dx + dy * dy));
      if (d <= band + 1e-4f && (dx || dy)) off.push_back({dx, dy, d});
    }
  std::stable_sort(off.begin(), off.end(), [](const Off& a, const Off& b) { return a.d < b.d; });
  nearest = cv::Mat(mask.size(), CV_32SC2, cv::Scalar(-1, -1));
  distance = cv::Mat(mask.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (mask.at<uchar>(y, x)) { distance.at<float>(y, x) = 0; continue; }
      for (const Off& o : off) {
        const int sx = x + o.dx, sy = y + o.dy;
        if (sx < 0 || sy < 0 || sx >= mask.cols || sy >= mask.rows || !mask.at<uchar>(sy, sx)) continue;
        nearest.at<cv::Vec2i>(y, x) = {sx, sy};
        distance.at<float>(y, x) = o.d;
        break;
      }
    }
}

TEST(GBuffer, BandIsIdenticalToThePlainSearchOnShapesAndEdges) {
  // Discs, a thin line and a shape touching the image border, at the default band and a wide one.
  cv::Mat mask(90, 120, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, {40, 45}, 20, cv::Scalar(255), cv::FILLED);
  cv::circle(mask, {100, 20}, 6, cv::Scalar(255), cv::FILLED);
  cv::line(mask, {60, 80}, {118, 60}, cv::Scalar(255), 1);
  cv::rectangle(mask, {0, 0}, {8, 4}, cv::Scalar(255), cv::FILLED);
  for (int band : {0, 1, 10, 37}) {
    GBuffer gb;
    gb.mask = mask;
    compute_silhouette_band(gb, band);
    cv::Mat want_nearest, want_distance;
    reference_band(mask, band, want_nearest, want_distance);
    cv::Mat diff;
    cv::compare(gb.nearest.reshape(1), want_nearest.reshape(1), diff, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(diff), 0) << "band " << band;
    cv::compare(gb.band_distance, want_distance, diff, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(diff), 0) << "band " << band;
  }
  GBuffer empty;
  empty.mask = cv::Mat(8, 8, CV_8UC1, cv::Scalar(0));
  compute_silhouette_band(empty, 10);
  EXPECT_EQ(cv::countNonZero(empty.nearest.reshape(1) >= 0), 0);
}

TEST(GBuffer, BandIsIdenticalToThePlainSearchOnScatteredPixels) {
  // Few object pixels far apart: the distance transform's parabolas cross everywhere, and columns
  // without an object pixel lie between them.
  for (const std::uint64_t seed : {1, 2, 3, 4}) {
    Rng rng(seed);
    cv::Mat mask(61, 73, CV_8UC1, cv::Scalar(0));
    const int points = 1 + static_cast<int>(rng.below(12));
    for (int i = 0; i < points; ++i) mask.at<uchar>(int(rng.below(61)), int(rng.below(73))) = 255;
    for (int band : {3, 40}) {
      GBuffer gb;
      gb.mask = mask;
      compute_silhouette_band(gb, band);
      cv::Mat want_nearest, want_distance, diff;
      reference_band(mask, band, want_nearest, want_distance);
      cv::compare(gb.nearest.reshape(1), want_nearest.reshape(1), diff, cv::CMP_NE);
      EXPECT_EQ(cv::countNonZero(diff), 0) << "seed " << seed << " band " << band;
      cv::compare(gb.band_distance, want_distance, diff, cv::CMP_NE);
      EXPECT_EQ(cv::countNonZero(diff), 0) << "seed " << seed << " band " << band;
    }
  }
}

TEST(GBuffer, FromNormalsRenormalisesAndRefuses) {
  cv::Mat n, m;
  analytic_sphere(32, 12, n, m);
  n *= 1.05;
  GBuffer gb = gbuffer_from_normals(n, m);
  EXPECT_NO_THROW(gb.check());
  EXPECT_EQ(gb.band, kDefaultBand);

  cv::Mat bad = n.clone();
  bad.at<cv::Vec3f>(16, 16) = {std::nanf(""), 0, 1};
  EXPECT_THROW(gbuffer_from_normals(bad, m), std::invalid_argument);
  bad = n.clone();
  bad.at<cv::Vec3f>(16, 16) = {0, 0, 0};
  EXPECT_THROW(gbuffer_from_normals(bad, m), std::invalid_argument);
  bad = n.clone();
  bad.at<cv::Vec3f>(16, 16) = {0, 0, 3};
  EXPECT_THROW(gbuffer_from_normals(bad, m), std::invalid_argument);
  EXPECT_THROW(gbuffer_from_normals(n, cv::Mat(32, 32, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(gbuffer_from_normals(n, cv::Mat(31, 32, CV_8UC1, cv::Scalar(255))), std::invalid_argument);
}

TEST(GBuffer, FilesRoundTripThroughPngEncodings) {
  testing::TempDir dir;
  cv::Mat n, m;
  analytic_sphere(48, 20, n, m);
  const GBuffer gb = gbuffer_from_normals(n, m);
  for (int depth : {CV_8U, CV_16U}) {
    write_image(dir.file("n.png"), encode_normals(gb, depth));
    const GBuffer back = load_gbuffer(dir.file("n.png"));  // mask from non-zero pixels
    EXPECT_EQ(cv::norm(back.mask, gb.mask, cv::NORM_INF), 0);
    double worst = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x)
        if (gb.mask.at<uchar>(y, x)) worst = std::max(worst, cv::norm(cv::Vec3d(back.normals.at<cv::Vec3f>(y, x) - gb.normals.at<cv::Vec3f>(y, x))));
    EXPECT_LT(worst, depth == CV_8U ? 0.01 : 1e-4);
  }
}

TEST(GBuffer, MaskFileAndExr) {
  testing::TempDir dir;
  cv::Mat n, m;
  analytic_sphere(40, 15, n, m);
  write_image(dir.file("n.exr"), n);
  cv::Mat half = m.clone();
  half(cv::Rect(0, 0, 20, 40)) = 0;
  write_image(dir.file("m.png"), half);
  const GBuffer gb = load_gbuffer(dir.file("n.exr"), dir.file("m.png"));
  EXPECT_EQ(cv::countNonZero(gb.mask), cv::countNonZero(half));
  EXPECT_NEAR(gb.normals.at<cv::Vec3f>(20, 25)[0], n.at<cv::Vec3f>(20, 25)[0], 1e-6);
  write_image(dir.file("small.png"), cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
  EXPECT_THROW(load_gbuffer(dir.file("n.exr"), dir.file("small.png")), InputError);
}

TEST(GBuffer, AlphaChannelIsTheMaskWhenNoMaskFileIsGiven) {
  // RGBA normal map: alpha marks the object; outside it the stored colour is junk, not zero.
  testing::TempDir dir;
  cv::Mat n, m;
  analytic_sphere(40, 15, n, m);
  const GBuffer gb = gbuffer_from_normals(n, m);
  for (int depth : {CV_8U, CV_16U}) {
    cv::Mat rgb = encode_normals(gb, depth), rgba;
    rgb.setTo(cv::Scalar::all(depth == CV_8U ? 200 : 50000), m == 0);
    cv::Mat alpha;
    m.convertTo(alpha, depth, depth == CV_8U ? 1.0 : 257.0);
    cv::merge(std::vector<cv::Mat>{rgb, alpha}, rgba);  // 3 + 1 channels
    write_image(dir.file("n.png"), rgba);
    const GBuffer back = load_gbuffer(dir.file("n.png"));
    EXPECT_EQ(cv::norm(back.mask, gb.mask, cv::NORM_INF), 0) << depth;
  }
}

TEST(GBuffer, EmptyMaskFileIsRefused) {
  testing::TempDir dir;
  write_image(dir.file("z.png"), cv::Mat(8, 8, CV_8UC3, cv::Scalar(0, 0, 0)));
  EXPECT_THROW(load_gbuffer(dir.file("z.png")), InputError);
}

}  // namespace
}  // namespace ss
