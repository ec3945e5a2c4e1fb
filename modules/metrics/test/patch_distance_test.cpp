#include "ss/metrics/patch_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_images.hpp"

namespace ss::metrics {
namespace {
using testing::full_region;
using testing::grey32f;
using testing::noise_image;

cv::Mat shifted(const cv::Mat& img8, double shift) {
  cv::Mat f;
  img8.convertTo(f, CV_32FC3, 1 / 255.0, shift / 255.0);  // float: no clipping
  return f;
}

TEST(SlicedWasserstein, ZeroForIdenticalAndGrowsLinearlyWithAShift) {
  const cv::Mat a = noise_image(80, 80, 25, 1);
  const cv::Mat r = full_region(a.size());
  PatchDistanceOptions o;
  o.max_patches = 2000;  // fewer than the 6400 pixels: the sample is exercised too
  EXPECT_EQ(sliced_wasserstein(a, r, a, r, o), 0.0);
  const cv::Mat base = shifted(a, 0);
  const double d10 = sliced_wasserstein(base, r, shifted(a, 10), r, o);
  const double d20 = sliced_wasserstein(base, r, shifted(a, 20), r, o);
  EXPECT_NEAR(d10, 10.0, 3.0);  // E[(sum of a unit direction's components)^2] = 1
  EXPECT_NEAR(d20 / d10, 2.0, 1e-3);
}

TEST(SlicedWasserstein, IgnoresWherePatchesSitButNotWhatTheyAre) {
  // A noise image and a shuffled-by-translation copy (same distribution) are close; a smoother
  // noise of the same mean is far.
  const cv::Mat a = noise_image(96, 96, 30, 2);
  cv::Mat moved;
  cv::Mat(a(cv::Rect(40, 0, 56, 96))).copyTo(moved);
  cv::hconcat(moved, a(cv::Rect(0, 0, 40, 96)), moved);
  const cv::Mat other = noise_image(96, 96, 30, 3);
  const cv::Mat weak = noise_image(96, 96, 8, 2);
  const cv::Mat r = full_region(a.size());
  const double same = sliced_wasserstein(a, r, other, r);
  const double translated = sliced_wasserstein(a, r, moved, r);
  const double different = sliced_wasserstein(a, r, weak, r);
  EXPECT_LT(translated, 3.0);
  EXPECT_LT(same, 3.0);
  EXPECT_GT(different, 4 * same);
}

TEST(SlicedWasserstein, DeterministicForASeedAndRegionsOfDifferentSizes) {
  const cv::Mat a = noise_image(50, 50, 20, 4), b = noise_image(30, 40, 20, 5, 140);
  const cv::Mat ra = full_region(a.size()), rb = full_region(b.size());
  PatchDistanceOptions o;
  o.seed = 9;
  const double d1 = sliced_wasserstein(a, ra, b, rb, o), d2 = sliced_wasserstein(a, ra, b, rb, o);
  EXPECT_EQ(d1, d2);
  EXPECT_NEAR(d1, 12.0, 4.0);  // the mean differs by 12 levels
  o.seed = 10;
  EXPECT_NE(sliced_wasserstein(a, ra, b, rb, o), d1);
  EXPECT_TRUE(std::isnan(sliced_wasserstein(a, cv::Mat(a.size(), CV_8UC1, cv::Scalar(0)), b, rb)));
}

// Slow reference for patch = 1 (scalar luminance, direction +-1): W2 between sorted values.
TEST(SlicedWasserstein, OnePixelPatchesMatchTheSortedReference) {
  const cv::Mat a = noise_image(20, 20, 30, 6), b = noise_image(20, 20, 10, 7, 100);
  std::vector<double> va, vb;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      va.push_back(a.at<cv::Vec3b>(y, x)[0]);
      vb.push_back(b.at<cv::Vec3b>(y, x)[0]);
    }
  std::sort(va.begin(), va.end());
  std::sort(vb.begin(), vb.end());
  double w2 = 0;
  for (std::size_t i = 0; i < va.size(); ++i) w2 += (va[i] - vb[i]) * (va[i] - vb[i]);
  PatchDistanceOptions o;
  o.patch = 1;
  o.projections = 3;
  EXPECT_NEAR(sliced_wasserstein(a, full_region(a.size()), b, full_region(b.size()), o),
              std::sqrt(w2 / va.size()), 1e-3);
}

TEST(SlicedWasserstein, RefusesBadOptions) {
  PatchDistanceOptions o;
  o.patch = 6;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.projections = 0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.max_patches = 1;
  EXPECT_THROW(o.check(), std::invalid_argument);
}

}  // namespace
}  // namespace ss::metrics
