// The bilinear reader against its definition: corners, midpoints and clamping on small images by
// hand, then random points on random images against the four weights written out here.
#include "ss/core/bilinear.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ss/core/rng.hpp"

namespace ss {
namespace {

TEST(Bilinear, FloatReadsCornersMidpointsAndClamps) {
  const cv::Mat f = (cv::Mat_<float>(2, 3) << 0, 10, 20, 30, 40, 50);
  auto read = [&](cv::Point2d p) { return Bilinear(f.cols, f.rows, p).read_float(f); };
  EXPECT_FLOAT_EQ(read({2, 1}), 50.f);
  EXPECT_FLOAT_EQ(read({0.5, 0.5}), 20.f);
  EXPECT_FLOAT_EQ(read({1.25, 0}), 12.5f);
  EXPECT_FLOAT_EQ(read({-3, 7}), 30.f);  // clamped to the bottom-left corner
  EXPECT_FLOAT_EQ(read({9, -1}), 20.f);  // top-right
  const cv::Mat one = (cv::Mat_<float>(1, 1) << 7);
  EXPECT_FLOAT_EQ(Bilinear(1, 1, {0.3, 0.8}).read_float(one), 7.f);
  const cv::Mat row = (cv::Mat_<float>(1, 3) << 1, 3, 9);  // one row: y0 = y1 = 0
  EXPECT_FLOAT_EQ(Bilinear(row.size(), {1.5, 0.7}).read_float(row), 6.f);
}

TEST(Bilinear, Rgb8InterpolatesRoundsHalfAwayAndClamps) {
  cv::Mat img(2, 2, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {0, 0, 0};
  img.at<cv::Vec3b>(0, 1) = {100, 0, 0};
  img.at<cv::Vec3b>(1, 0) = {0, 100, 0};
  img.at<cv::Vec3b>(1, 1) = {100, 100, 200};
  EXPECT_EQ(sample_bilinear(img, {0.5, 0.5}), cv::Vec3b(50, 50, 50));
  EXPECT_EQ(sample_bilinear(img, {1.0, 0.0}), cv::Vec3b(100, 0, 0));
  EXPECT_EQ(sample_bilinear(img, {-5, 9}), cv::Vec3b(0, 100, 0));
  // At (0.25, 0.25) channel 2 is 0.25 * 0.25 * 200 = 12.5, which rounds away to 13.
  EXPECT_EQ(sample_bilinear(img, {0.25, 0.25}), cv::Vec3b(25, 25, 13));
  const cv::Vec3d d = Bilinear(img.size(), {0.25, 0.25}).read_vec3d(img);
  EXPECT_DOUBLE_EQ(d[0], 25.0);
  EXPECT_DOUBLE_EQ(d[1], 25.0);
  EXPECT_DOUBLE_EQ(d[2], 12.5);
}

TEST(Bilinear, RandomPointsMatchTheFourWeights) {
  // Images that are views into a larger one (rows not contiguous), points inside, on the edges and
  // beyond them.
  Rng rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int cols = 1 + static_cast<int>(rng.below(9)), rows = 1 + static_cast<int>(rng.below(9));
    cv::Mat big8(rows + 2, cols + 3, CV_8UC3), bigf(rows + 2, cols + 3, CV_32F);
    cv::randu(big8, 0, 256);
    cv::randu(bigf, -100.f, 100.f);
    const cv::Mat rgb8 = big8(cv::Rect(1, 1, cols, rows)), f32 = bigf(cv::Rect(2, 1, cols, rows));
    for (int i = 0; i < 200; ++i) {
      const cv::Point2d p(rng.uniform(-2.0, cols + 1.0), rng.uniform(-2.0, rows + 1.0));
      const double x = std::clamp(p.x, 0.0, cols - 1.0), y = std::clamp(p.y, 0.0, rows - 1.0);
      const int x0 = std::min(static_cast<int>(std::floor(x)), std::max(0, cols - 2));
      const int y0 = std::min(static_cast<int>(std::floor(y)), std::max(0, rows - 2));
      const int x1 = std::min(x0 + 1, cols - 1), y1 = std::min(y0 + 1, rows - 1);
      const double fx = x - x0, fy = y - y0;
      auto expect = [&](auto at) {
        return (1 - fx) * (1 - fy) * at(y0, x0) + fx * (1 - fy) * at(y0, x1) + (1 - fx) * fy * at(y1, x0) +
               fx * fy * at(y1, x1);
      };
      const Bilinear taps(cols, rows, p);
      EXPECT_NEAR(taps.read_float(f32), expect([&](int r, int c) { return double(f32.at<float>(r, c)); }), 1e-4);
      const cv::Vec3d d = taps.read_vec3d(rgb8);
      const cv::Vec3b b = taps.read_vec3b(rgb8);
      for (int k = 0; k < 3; ++k) {
        const double want = expect([&](int r, int c) { return double(rgb8.at<cv::Vec3b>(r, c)[k]); });
        EXPECT_NEAR(d[k], want, 1e-9);
        EXPECT_EQ(b[k], static_cast<int>(std::lround(d[k])));
      }
    }
  }
}

// The 8-bit reads' rounding against its definition: clamped to 0..255, then round half away from
// zero (std::lround), over every quarter from -2 to 258 (the halves are the ties) and random values.
TEST(Bilinear, RoundsToABytesAsClampedRoundHalfAway) {
  const auto want = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0))); };
  for (int k = -8; k <= 4 * 258; ++k) {
    const double v = k / 4.0;
    EXPECT_EQ(Bilinear::round_to_byte(v), want(v)) << v;
  }
  Rng rng(11);
  for (int i = 0; i < 10000; ++i) {
    const double v = rng.uniform(-10.0, 270.0);
    ASSERT_EQ(Bilinear::round_to_byte(v), want(v)) << v;
  }
}

}  // namespace
}  // namespace ss
