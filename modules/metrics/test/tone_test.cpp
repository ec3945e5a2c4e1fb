#include "ss/metrics/tone.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_images.hpp"

namespace ss::metrics {
namespace {
using testing::full_region;
using testing::grey32f;
using testing::noise_image;

TEST(Tone, ConstantShiftIsTheShift) {
  const cv::Mat a(30, 30, CV_8UC3, cv::Scalar(100, 100, 100)), b(30, 30, CV_8UC3, cv::Scalar(110, 110, 110));
  EXPECT_NEAR(tone_error(a, b, full_region(a.size())), 10.0, 1e-3);
}

TEST(Tone, IgnoresGrainThatAveragesToTheSameTone) {
  // Fine zero-mean grain around the same tone is almost invisible after the blur.
  const cv::Mat flat(80, 80, CV_8UC3, cv::Scalar(128, 128, 128));
  const cv::Mat grain = noise_image(80, 80, 20, 11);
  const cv::Mat darker(80, 80, CV_8UC3, cv::Scalar(108, 108, 108));
  const cv::Mat r = full_region(flat.size());
  const double e_grain = tone_error(flat, grain, r), e_dark = tone_error(flat, darker, r);
  EXPECT_LT(e_grain, 4.0);
  EXPECT_NEAR(e_dark, 20.0, 1e-3);
  ToneOptions wide;
  wide.sigma = 6;
  EXPECT_LT(tone_error(flat, grain, r, wide), e_grain);
}

TEST(Tone, BackgroundOutsideTheRegionDoesNotLeakIn) {
  // Same object tone, very different backgrounds: no error inside the object.
  cv::Mat region(40, 40, CV_8UC1, cv::Scalar(0));
  region(cv::Rect(10, 10, 20, 20)).setTo(255);
  cv::Mat a(40, 40, CV_8UC3, cv::Scalar(255, 255, 255)), b(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  a.setTo(cv::Scalar(90, 90, 90), region);
  b.setTo(cv::Scalar(90, 90, 90), region);
  EXPECT_NEAR(tone_error(a, b, region), 0.0, 1e-3);
  EXPECT_GT(tone_error(a, b, full_region(a.size())), 50.0);
}

TEST(Tone, FloatImagesUseTheSameUnits) {
  const cv::Mat a = grey32f(20, 20, [](int, int) { return 0.5; });
  const cv::Mat b = grey32f(20, 20, [](int, int) { return 0.6; });
  EXPECT_NEAR(tone_error(a, b, full_region(a.size())), 25.5, 1e-3);
}

TEST(Tone, RefusesBadOptionsAndInputs) {
  ToneOptions o;
  o.sigma = -1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  const cv::Mat a(10, 10, CV_8UC3, cv::Scalar(0));
  EXPECT_THROW(tone_error(a, a, full_region(a.size()), o), std::invalid_argument);
  EXPECT_THROW(tone_error(a, a, cv::Mat(10, 10, CV_8UC3, cv::Scalar(0))), std::invalid_argument);
  EXPECT_TRUE(std::isnan(tone_error(a, a, cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)))));
}

}  // namespace
}  // namespace ss::metrics
