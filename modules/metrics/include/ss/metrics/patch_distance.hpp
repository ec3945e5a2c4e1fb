// Patch-distribution distance: the sliced Wasserstein distance between the sets of 7x7 luminance
// patches of two regions. It asks whether the output is made of the same little pieces as the
// reference, in the same proportions, regardless of where they sit.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace ss::metrics {

struct PatchDistanceOptions {
  int patch = 7;            // patch side in px (odd, 1 to 15); pixels beyond the image are replicated
  int projections = 64;     // random unit directions (1 to 4096)
  int max_patches = 4096;   // patches per region, a seeded sample when there are more (>= 16)
  std::uint64_t seed = 0;   // directions and the sample

  void check() const;
};

// sqrt(mean over directions of W2^2) between the projected patch sets, in luminance levels
// (0..255). Patches are taken at every pixel of each region (centre inside). Regions may have
// different sizes and come from different images (output against the style atlas, say): the
// 1-D distance is between the empirical quantile functions. Both sets are sampled with the same
// seeded generator, so identical inputs give exactly 0. A uniform luminance shift by c gives
// about |c| (exactly proportional to c for fixed directions). NaN when a region is empty.
double sliced_wasserstein(const cv::Mat& a, const cv::Mat& region_a, const cv::Mat& b,
                          const cv::Mat& region_b, const PatchDistanceOptions& options = {});

}  // namespace ss::metrics
