// The backward warp against shifts and ramps worked out by hand, the EXR round trip and its
// refusals, and the colour coding's fixed points.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "ss/core/check.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/rng.hpp"
#include "ss/motion/motion.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::motion {
namespace {

MotionField constant_field(cv::Size size, float dx, float dy) {
  MotionField f = still_field(size);
  f.motion.setTo(cv::Scalar(dx, dy));
  return f;
}

TEST(Warp, IntegerMotionIsAShiftedCopy) {
  cv::Mat img(20, 30, CV_8UC3);
  cv::randu(img, 0, 256);
  for (const Interpolation mode : {Interpolation::Linear, Interpolation::Nearest}) {
    const Warped w = warp(img, constant_field(img.size(), 3, -2), mode);
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        const bool inside = x + 3 < img.cols && y - 2 >= 0;
        ASSERT_EQ(w.valid.at<uchar>(y, x) != 0, inside) << x << "," << y;
        if (inside) ASSERT_EQ(w.image.at<cv::Vec3b>(y, x), img.at<cv::Vec3b>(y - 2, x + 3));
        else ASSERT_EQ(w.image.at<cv::Vec3b>(y, x), cv::Vec3b(0, 0, 0));
      }
    }
  }
}

TEST(Warp, LinearReproducesARampAtFractionalMotion) {
  // Bilinear interpolation is exact on a function linear in x and y.
  cv::Mat ramp(40, 50, CV_32FC1);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = 0.7f * x - 1.3f * y + 5;
  MotionField f = still_field(ramp.size());
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x)
      f.motion.at<cv::Vec2f>(y, x) = {float(2.5 * std::sin(0.3 * y)), float(1.75 * std::cos(0.2 * x))};
  const Warped w = warp(ramp, f);
  int checked = 0;
  for (int y = 0; y < ramp.rows; ++y) {
    for (int x = 0; x < ramp.cols; ++x) {
      const cv::Vec2f m = f.motion.at<cv::Vec2f>(y, x);
      const double qx = x + m[0], qy = y + m[1];
      const bool interior = qx >= 0 && qx <= ramp.cols - 1 && qy >= 0 && qy <= ramp.rows - 1;
      if (!interior) continue;
      ASSERT_TRUE(w.valid.at<uchar>(y, x));
      ASSERT_NEAR(w.image.at<float>(y, x), 0.7 * qx - 1.3 * qy + 5, 1e-4) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1500);
}

TEST(Warp, DisoccludedAndOffImagePixelsTakeTheFill) {
  // A source map (CV_32SC2) carried nearest-neighbour, as the temporal synthesis will.
  cv::Mat source(10, 12, CV_32SC2);
  for (int y = 0; y < source.rows; ++y)
    for (int x = 0; x < source.cols; ++x) source.at<cv::Vec2i>(y, x) = {100 + x, 200 + y};
  MotionField f = constant_field(source.size(), 0.49f, -0.5f);
  f.disocclusion.at<uchar>(4, 5) = 255;
  const Warped w = warp(source, f, Interpolation::Nearest, cv::Scalar(-1, -1));
  EXPECT_EQ(w.image.at<cv::Vec2i>(4, 5), cv::Vec2i(-1, -1));
  EXPECT_EQ(w.valid.at<uchar>(4, 5), 0);
  // 0.49 rounds to the same column; -0.5 lands on the top edge of the pixel's own area (areas run
  // from centre - 0.5 inclusive), so the same row.
  EXPECT_EQ(w.image.at<cv::Vec2i>(3, 7), cv::Vec2i(107, 203));
  // The landing point x = 11.49 is on the last column's area; y = -0.5 is the first row's edge.
  EXPECT_EQ(w.image.at<cv::Vec2i>(0, 11), cv::Vec2i(111, 200));
  EXPECT_EQ(w.valid.at<uchar>(0, 11), 255);
  const Warped out = warp(source, constant_field(source.size(), 0.5f, 0), Interpolation::Nearest, cv::Scalar(-1, -1));
  EXPECT_EQ(out.valid.at<uchar>(0, 11), 0);  // x = 11.5 is past the image
  EXPECT_EQ(out.image.at<cv::Vec2i>(0, 11), cv::Vec2i(-1, -1));
}

TEST(Warp, RefusesWhatItCannotInterpolate) {
  const MotionField f = still_field({4, 4});
  EXPECT_THROW(warp(cv::Mat(4, 4, CV_32SC2, cv::Scalar::all(0)), f, Interpolation::Linear), std::invalid_argument);
  EXPECT_THROW(warp(cv::Mat(), f), std::invalid_argument);
  MotionField bad = still_field({4, 4});
  bad.motion.at<cv::Vec2f>(1, 1)[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(warp(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), bad), std::invalid_argument);
  bad.disocclusion = cv::Mat(3, 4, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(bad.check(), std::invalid_argument);
}

TEST(MotionField, CheckRefusesEveryNonFiniteValueAndTakesEveryFiniteOne) {
  // Against cv::checkRange, the definition: each of NaN, +inf, -inf at each place of a field whose
  // rows are not contiguous (a view into a wider one), and the extreme finite values.
  const float values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::max(),
                          -std::numeric_limits<float>::max(), std::numeric_limits<float>::denorm_min(), -0.f};
  const cv::Mat wide(5, 9, CV_32FC2, cv::Scalar::all(0));
  for (const float v : values) {
    for (int y = 0; y < 5; ++y) {
      for (int x = 0; x < 7; ++x) {
        for (int c = 0; c < 2; ++c) {
          MotionField f{wide.clone()(cv::Rect(1, 0, 7, 5)), cv::Mat(5, 7, CV_8UC1, cv::Scalar(0))};
          f.motion.at<cv::Vec2f>(y, x)[c] = v;
          if (cv::checkRange(f.motion)) {
            EXPECT_NO_THROW(f.check());
          } else {
            EXPECT_THROW(f.check(), std::invalid_argument) << v << " at " << x << ", " << y << ", " << c;
          }
        }
      }
    }
  }
}

TEST(MotionFile, RoundTripsThroughExrAndRefusesOtherFiles) {
  ss::testing::TempDir dir;
  MotionField f = still_field({17, 9});
  ss::Rng rng(3);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 17; ++x) {
      f.motion.at<cv::Vec2f>(y, x) = {float(rng.uniform() * 40 - 20), float(rng.uniform() * 0.01)};
      f.disocclusion.at<uchar>(y, x) = (x * y) % 3 == 0 ? 255 : 0;
    }
  write_motion(dir.file("m.exr"), f);
  const MotionField back = read_motion(dir.file("m.exr"));
  EXPECT_EQ(cv::norm(back.motion, f.motion, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(back.disocclusion, f.disocclusion, cv::NORM_INF), 0);
  EXPECT_THROW(write_motion(dir.file("m.png"), f), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.png")));
  // An EXR whose third channel is not a mask, a PNG, and a missing file.
  write_image(dir.file("half.exr"), cv::Mat(4, 4, CV_32FC3, cv::Scalar(1, 2, 0.5)));
  EXPECT_THROW(read_motion(dir.file("half.exr")), InputError);
  write_image(dir.file("m8.png"), cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_THROW(read_motion(dir.file("m8.png")), InputError);
  EXPECT_THROW(read_motion(dir.file("none.exr")), InputError);
}

TEST(FlowColour, WheelFixedPoints) {
  MotionField f = still_field({5, 1});
  f.motion.at<cv::Vec2f>(0, 1) = {4, 0};   // right, at the maximum
  f.motion.at<cv::Vec2f>(0, 2) = {-4, 0};  // left
  f.motion.at<cv::Vec2f>(0, 3) = {2, 0};   // right, half the maximum
  f.disocclusion.at<uchar>(0, 4) = 255;
  const cv::Mat c = flow_colour(f);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));  // no motion: white
  const cv::Vec3b right = c.at<cv::Vec3b>(0, 1), left = c.at<cv::Vec3b>(0, 2), half = c.at<cv::Vec3b>(0, 3);
  EXPECT_EQ(right[0], 255);  // red
  EXPECT_EQ(right[1], 0);
  EXPECT_EQ(left[0], 0);  // cyan-blue
  EXPECT_EQ(left[2], 255);
  EXPECT_EQ(half[0], 255);  // the same hue, half saturated
  EXPECT_NEAR(half[1], 127, 1);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 4), cv::Vec3b(0, 0, 0));  // disoccluded: black
  EXPECT_EQ(flow_colour(f, 8).at<cv::Vec3b>(0, 1), half);  // a longer scale halves the saturation
}

}  // namespace
}  // namespace ss::motion
