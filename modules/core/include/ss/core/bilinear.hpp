// The bilinear reader: the four taps around a sub-pixel point and their fractions, found once and
// read from any image of that size.
//
// Definition: p is clamped to [0, cols - 1] x [0, rows - 1]; x0 = min(floor(x), cols - 2) (0 on a
// one-column image), x1 = min(x0 + 1, cols - 1), fx = x - x0, and the same along y. A channel's
// value is (1 - fy) ((1 - fx) a + fx b) + fy ((1 - fx) c + fx d) in double, a b the row-y0 taps and
// c d the row-y1 taps, evaluated in that order (every caller's bytes depend on it). Reads as float
// round that value once to float; reads as 8-bit round it half away from zero after clamping it to
// 0..255; reads as double keep it. Every bilinear read in the project (the lit sphere, the warp,
// the temporal unit's W_q, calibration) goes through this class, so they share one definition.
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

  // The rows and the columns the taps lie on.
  int row0() const { return y0_; }
  int row1() const { return y1_; }
  int col0() const { return x0_; }
  int col1() const { return x1_; }

  // The mix of the taps' values, a b on row0() (col0(), col1()) and c d on row1(): for values made
  // at the taps alone (a function of a pixel read where it is needed, not an image made whole).
  double mix(double a, double b, double c, double d) const {
    return (1 - fy_) * ((1 - fx_) * a + fx_ * b) + fy_ * ((1 - fx_) * c + fx_ * d);
  }

  // Channel c of an image of T with cn channels a pixel, unrounded, given its rows row0() and
  // row1(): for loops that keep an image's data and step in locals (a byte store may alias a
  // cv::Mat's fields, so reading them through the Mat reloads them every pixel).
  template <class T>
  double mix_rows(const T* r0, const T* r1, int cn = 1, int c = 0) const {
    return mix(r0[x0_ * cn + c], r0[x1_ * cn + c], r1[x0_ * cn + c], r1[x1_ * cn + c]);
  }

  // A CV_32FC1 image of the taps' size.
  float read_float(const cv::Mat& f32) const {
    return static_cast<float>(mix_rows(f32.ptr<float>(y0_), f32.ptr<float>(y1_)));
  }

  // A CV_8UC3 image of the taps' size, unrounded.
  cv::Vec3d read_vec3d(const cv::Mat& rgb8) const {
    const std::uint8_t* r0 = rgb8.ptr<std::uint8_t>(y0_);
    const std::uint8_t* r1 = rgb8.ptr<std::uint8_t>(y1_);
    cv::Vec3d out;
    for (int k = 0; k < 3; ++k) out[k] = mix_rows(r0, r1, 3, k);
    return out;
  }

  // A CV_8UC3 image of the taps' size, rounded half away from zero and saturated.
  cv::Vec3b read_vec3b(const cv::Mat& rgb8) const {
    const cv::Vec3d v = read_vec3d(rgb8);
    cv::Vec3b out;
    for (int k = 0; k < 3; ++k) out[k] = round_to_byte(v[k]);
    return out;
  }

  // The 8-bit reads' rounding: clamped to 0..255, then half away from zero (round_half_away on
  // that range, without its large-value test).
  static std::uint8_t round_to_byte(double v) {
    v = std::clamp(v, 0.0, 255.0);
    const int i = static_cast<int>(v);
    return static_cast<std::uint8_t>(i + (v - i >= 0.5));
  }

 private:
  int x0_, y0_, x1_, y1_;
  double fx_, fy_;
};

// The lit sphere's read: an RGB8 image at p, clamped, rounded.
inline cv::Vec3b sample_bilinear(const cv::Mat& rgb8, cv::Point2d p) {
  return Bilinear(rgb8.cols, rgb8.rows, p).read_vec3b(rgb8);
}

}  // namespace ss
