// Synthetic images shared by the metrics tests.
#pragma once

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "ss/core/rng.hpp"

namespace ss::metrics::testing {

// Mid-grey plus seeded Gaussian noise of the given sigma, the same in all channels.
inline cv::Mat noise_image(int w, int h, double sigma, std::uint64_t seed, double base = 128) {
  Rng rng(seed);
  cv::Mat img(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int v = std::clamp(int(std::lround(base + sigma * rng.normal())), 0, 255);
      img.at<cv::Vec3b>(y, x) = {uchar(v), uchar(v), uchar(v)};
    }
  return img;
}

// Float RGB image from a luminance function (grey, values in [0, 1]).
template <class F>
cv::Mat grey32f(int w, int h, F f) {
  cv::Mat img(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = float(f(x, y));
      img.at<cv::Vec3f>(y, x) = {v, v, v};
    }
  return img;
}

inline cv::Mat full_region(cv::Size s) { return cv::Mat(s, CV_8UC1, cv::Scalar(255)); }

}  // namespace ss::metrics::testing
