#include <algorithm>
#include <cmath>
#include <cstring>

#include "ss/core/bilinear.hpp"
#include "ss/core/check.hpp"
#include "ss/motion/motion.hpp"

namespace ss::motion {

namespace {

// Bilinear at (qx, qy), already clamped to the pixel centres' range, for one element of T: core's
// reader, rounded as OpenCV rounds to T.
template <class T>
void sample_linear(const cv::Mat& image, double qx, double qy, T* out) {
  const int cn = image.channels();
  const Bilinear taps(image.cols, image.rows, {qx, qy});
  const T* r0 = image.ptr<T>(taps.row0());
  const T* r1 = image.ptr<T>(taps.row1());
  for (int c = 0; c < cn; ++c) out[c] = cv::saturate_cast<T>(taps.mix_rows(r0, r1, cn, c));
}

}  // namespace

Warped warp(const cv::Mat& image, const MotionField& field, Interpolation interpolation, const cv::Scalar& fill) {
  field.check();
  check_arg(!image.empty(), "image", "empty", "an image to warp");
  check_arg(image.channels() <= 4, "image", std::to_string(image.channels()) + " channels", "1 to 4 channels");
  if (interpolation == Interpolation::Linear) {
    check_arg(image.depth() == CV_8U || image.depth() == CV_32F, "image", "of depth " + std::to_string(image.depth()),
              "CV_8U or CV_32F for linear interpolation (Nearest takes any type)");
  }
  Warped out{cv::Mat(field.size(), image.type(), fill), cv::Mat(field.size(), CV_8UC1, cv::Scalar(0))};
  const std::size_t elem = image.elemSize();
  const double x_max = image.cols - 1, y_max = image.rows - 1;
  for (int y = 0; y < out.image.rows; ++y) {
    const auto* m = field.motion.ptr<cv::Vec2f>(y);
    const auto* d = field.disocclusion.ptr<std::uint8_t>(y);
    auto* valid = out.valid.ptr<std::uint8_t>(y);
    for (int x = 0; x < out.image.cols; ++x) {
      if (d[x]) continue;
      const double qx = x + double(m[x][0]), qy = y + double(m[x][1]);
      if (!(qx >= -0.5 && qx < x_max + 0.5 && qy >= -0.5 && qy < y_max + 0.5)) continue;
      valid[x] = 255;
      const double cx = std::clamp(qx, 0.0, x_max), cy = std::clamp(qy, 0.0, y_max);
      uchar* dst = out.image.ptr(y) + x * elem;
      if (interpolation == Interpolation::Nearest) {
        // Round half up, as pixel areas run from centre - 0.5 (inclusive) to centre + 0.5.
        const int sx = std::min(int(std::floor(cx + 0.5)), image.cols - 1);
        const int sy = std::min(int(std::floor(cy + 0.5)), image.rows - 1);
        std::memcpy(dst, image.ptr(sy) + sx * elem, elem);
      } else if (image.depth() == CV_8U) {
        sample_linear<std::uint8_t>(image, cx, cy, dst);
      } else {
        sample_linear<float>(image, cx, cy, reinterpret_cast<float*>(dst));
      }
    }
  }
  return out;
}

}  // namespace ss::motion
