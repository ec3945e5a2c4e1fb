// The warping error of Lai et al. 2018 ("Learning blind video temporal consistency"): how much a
// sequence changes along its own motion, frame to frame.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "ss/motion/motion.hpp"

namespace ss::sequence {

struct WarpingError {
  double mean_squared = 0;  // luminance^2 (0..255 levels), over the pixels compared; 0 when none
  std::int64_t pixels = 0;  // the pixels compared
};

// The mean over frame t's pixels of (Y_t(p) - Y'(p))^2, Y' the next frame warped back along the
// exact motion of frame t's pixels to it (ss::motion::warp, bilinear: Y'(p) = Y_t+1(p + motion(p))),
// Y = 0.299 r + 0.587 g + 0.114 b in float; the pixels disoccluded in `to_next`, or landing off the
// next image, are left out. `frame` and `next` CV_8UC3 of `to_next`'s size. Throws
// std::invalid_argument naming the argument otherwise.
WarpingError warping_error(const cv::Mat& frame, const cv::Mat& next, const motion::MotionField& to_next);

}  // namespace ss::sequence
