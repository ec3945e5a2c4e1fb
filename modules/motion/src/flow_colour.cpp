#include <algorithm>
#include <cmath>
#include <vector>

#include "ss/core/check.hpp"
#include "ss/motion/motion.hpp"

namespace ss::motion {

namespace {

// The Middlebury colour wheel: red, yellow, green, cyan, blue, magenta, with more steps where the
// eye tells hues apart best (Baker et al. 2011, the flow-code of their benchmark).
std::vector<cv::Vec3d> colour_wheel() {
  std::vector<cv::Vec3d> wheel;
  const int ry = 15, yg = 6, gc = 4, cb = 11, bm = 13, mr = 6;
  for (int i = 0; i < ry; ++i) wheel.push_back({255, 255.0 * i / ry, 0});
  for (int i = 0; i < yg; ++i) wheel.push_back({255 - 255.0 * i / yg, 255, 0});
  for (int i = 0; i < gc; ++i) wheel.push_back({0, 255, 255.0 * i / gc});
  for (int i = 0; i < cb; ++i) wheel.push_back({0, 255 - 255.0 * i / cb, 255});
  for (int i = 0; i < bm; ++i) wheel.push_back({255.0 * i / bm, 0, 255});
  for (int i = 0; i < mr; ++i) wheel.push_back({255, 0, 255 - 255.0 * i / mr});
  return wheel;
}

}  // namespace

cv::Mat flow_colour(const MotionField& field, double max_length) {
  field.check();
  check_arg(std::isfinite(max_length) && max_length >= 0, "max_length", max_length, "0 (the longest motion) or more px");
  if (max_length == 0) {
    for (int y = 0; y < field.motion.rows; ++y)
      for (int x = 0; x < field.motion.cols; ++x)
        if (!field.disocclusion.at<std::uint8_t>(y, x))
          max_length = std::max(max_length, double(cv::norm(field.motion.at<cv::Vec2f>(y, x))));
    if (max_length == 0) max_length = 1;
  }
  static const std::vector<cv::Vec3d> wheel = colour_wheel();
  const int n = int(wheel.size());
  cv::Mat rgb(field.size(), CV_8UC3, cv::Scalar::all(0));
  for (int y = 0; y < rgb.rows; ++y) {
    for (int x = 0; x < rgb.cols; ++x) {
      if (field.disocclusion.at<std::uint8_t>(y, x)) continue;
      const cv::Vec2f m = field.motion.at<cv::Vec2f>(y, x);
      const double fx = m[0] / max_length, fy = m[1] / max_length;
      const double length = std::hypot(fx, fy);
      const double k = (std::atan2(-fy, -fx) / M_PI + 1) / 2 * (n - 1);
      const int k0 = int(k), k1 = (k0 + 1) % n;
      const double f = k - k0;
      cv::Vec3b& out = rgb.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) {
        double v = ((1 - f) * wheel[k0][c] + f * wheel[k1][c]) / 255;
        v = length <= 1 ? 1 - length * (1 - v) : v * 0.75;  // beyond max_length: darker
        out[c] = cv::saturate_cast<std::uint8_t>(255 * v);
      }
    }
  }
  return rgb;
}

}  // namespace ss::motion
