#include "ss/sequence/warping_error.hpp"

#include <string>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"

namespace ss::sequence {

namespace {

cv::Mat luminance_plane(const cv::Mat& rgb, const char* name, cv::Size size) {
  check_arg(rgb.type() == CV_8UC3 && rgb.size() == size, name,
            std::to_string(rgb.cols) + " x " + std::to_string(rgb.rows) + " of type " + std::to_string(rgb.type()),
            "an RGB image (CV_8UC3) of the motion's size, " + std::to_string(size.width) + " x " +
                std::to_string(size.height));
  cv::Mat y(rgb.size(), CV_32F);
  for (int r = 0; r < rgb.rows; ++r)
    for (int c = 0; c < rgb.cols; ++c) y.at<float>(r, c) = luminance(rgb.at<cv::Vec3b>(r, c));
  return y;
}

}  // namespace

WarpingError warping_error(const cv::Mat& frame, const cv::Mat& next, const motion::MotionField& to_next) {
  to_next.check();
  const cv::Mat y0 = luminance_plane(frame, "frame", to_next.size());
  const cv::Mat y1 = luminance_plane(next, "next", to_next.size());
  const motion::Warped w = motion::warp(y1, to_next, motion::Interpolation::Linear);
  WarpingError e;
  double sum = 0;
  for (int r = 0; r < y0.rows; ++r) {
    for (int c = 0; c < y0.cols; ++c) {
      if (!w.valid.at<std::uint8_t>(r, c)) continue;
      const double d = static_cast<double>(y0.at<float>(r, c)) - w.image.at<float>(r, c);
      sum += d * d;
      ++e.pixels;
    }
  }
  e.mean_squared = e.pixels ? sum / static_cast<double>(e.pixels) : 0.0;
  return e;
}

}  // namespace ss::sequence
