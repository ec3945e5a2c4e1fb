// The bilinear reader: the four taps around a sub-pixel point and their fractions, found once and
// read from any image of that size.
//
// Definition: p is clamped to [0, cols - 1] x [0, rows - 1]; x0 = min(floor(x), cols - 2) (0 on a
// one-column image), x1 = min(x0 + 1, cols - 1), fx = x - x0, and the same along y. A channel's
// value is (1 - fy) ((1 - fx) a + fx b) + fy ((1 - fx) c + fx d) in double, a b the row-y0 taps and
// c d the row-y1 taps, evaluated in that order (every caller's bytes depend on it). Reads as float
// round that value once to float; reads as 8-bit round it half away from zero after clamping it to
// 0..255; reads as double keep it.
#pragma once

#include <algorithm>
#include <cstdint>

#include <opencv2/core.hpp>

#include "ss/core/round.hpp"

namespace ss {

class Bilinear {
 public:
  Bilinear(int cols, int rows, cv::Point2d p) {
    const double x = std::clamp(p.x, 0.0, cols - 1.0), y = std::clamp(p.y, 0.0, rows - 1.0);
    x0_ = std::min(static_cast<int>(x), cols - 2 < 0 ? 0 : cols - 2);
    y0_ = std::min(static_cast<int>(y), rows - 2 < 0 ? 0 : rows - 2);
    x1_ = std::min(x0_ + 1, cols - 1);
    y1_ = std::min(y0_ + 1, rows - 1);
    fx_ = x - x0_;
    fy_ = y - y0_;
  }
  Bilinear(cv::Size size, cv::Point2d p) : Bilinear(size.width, size.height, p) {}

  // A CV_32FC1 image of the taps' size.
  float read_float(const cv::Mat& f32) const {
    const float* r0 = f32.ptr<float>(y0_);
    const float* r1 = f32.ptr<float>(y1_);
    return static_cast<float>(mix(r0[x0_], r0[x1_], r1[x0_], r1[x1_]));
  }

  // A CV_8UC3 image of the taps' size, unrounded.
  cv::Vec3d read_vec3d(const cv::Mat& rgb8) const {
    const cv::Vec3b* r0 = rgb8.ptr<cv::Vec3b>(y0_);
    const cv::Vec3b* r1 = rgb8.ptr<cv::Vec3b>(y1_);
    cv::Vec3d out;
    for (int k = 0; k < 3; ++k) out[k] = mix(r0[x0_][k], r0[x1_][k], r1[x0_][k], r1[x1_][k]);
    return out;
  }

  // A CV_8UC3 image of the taps' size, rounded half away from zero and saturated.
  cv::Vec3b read_vec3b(const cv::Mat& rgb8) const {
    const cv::Vec3d v = read_vec3d(rgb8);
    cv::Vec3b out;
    for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(round_half_away(std::clamp(v[k], 0.0, 255.0)));
    return out;
  }

 private:
  double mix(double a, double b, double c, double d) const {
    return (1 - fy_) * ((1 - fx_) * a + fx_ * b) + fy_ * ((1 - fx_) * c + fx_ * d);
  }

  int x0_, y0_, x1_, y1_;
  double fx_, fy_;
};

// The lit sphere's read: an RGB8 image at p, clamped, rounded.
inline cv::Vec3b sample_bilinear(const cv::Mat& rgb8, cv::Point2d p) {
  return Bilinear(rgb8.cols, rgb8.rows, p).read_vec3b(rgb8);
}

}  // namespace ss
