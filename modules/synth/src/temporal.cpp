#include "temporal.hpp"

#include <limits>
#include <string>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/round.hpp"

namespace ss::synth::detail {

namespace {

void check_history(const FrameHistory& h, cv::Size size) {
  h.motion.check();
  const auto fits = [&](const cv::Mat& m, int type, const char* name, cv::Size want) {
    check_arg(!m.empty() && m.type() == type && m.size() == want, name, m.empty() ? std::string("empty") : "a " +
              std::to_string(m.cols) + " x " + std::to_string(m.rows) + " image of type " + std::to_string(m.type()),
              "an image of type " + std::to_string(type) + ", " + std::to_string(want.width) + " x " +
                  std::to_string(want.height));
  };
  fits(h.motion.motion, CV_32FC2, "history.motion", size);
  fits(h.rgb, CV_8UC3, "history.rgb", h.rgb.empty() ? size : h.rgb.size());
  fits(h.source, CV_32SC2, "history.source", h.rgb.size());
  fits(h.position, CV_32FC2, "history.position", h.rgb.size());
  fits(h.anchor, CV_32FC2, "history.anchor", h.rgb.size());
}

// The motion of band pixel (x, y) of frame t + 1 back to frame t: that of its nearest object pixel
// s, or of the first pixel inward from s (up to 3 px on, along q -> s) whose surface point frame t
// saw; false when none was seen.
bool silhouette_motion(const ss::motion::MotionField& mf, const GBuffer& gb, int x, int y, cv::Vec2f& out) {
  const cv::Vec2i s = gb.nearest.at<cv::Vec2i>(y, x);
  const double ux = s[0] - x, uy = s[1] - y, len = std::hypot(ux, uy);
  if (len <= 0) return false;
  for (int k = 0; k <= 3; ++k) {
    const int px = static_cast<int>(std::lround(s[0] + k * ux / len)), py = static_cast<int>(std::lround(s[1] + k * uy / len));
    if (px < 0 || py < 0 || px >= gb.mask.cols || py >= gb.mask.rows) return false;
    if (!gb.mask.at<std::uint8_t>(py, px)) return false;
    if (mf.disocclusion.at<std::uint8_t>(py, px)) continue;
    out = mf.motion.at<cv::Vec2f>(py, px);
    return true;
  }
  return false;
}

}  // namespace

Temporal::Temporal(const FrameHistory* given, const GBuffer& gb, const StyleAtlas& atlas, const Options& o,
                   std::ptrdiff_t stride, std::ptrdiff_t origin)
    : width_(gb.mask.cols), atlas_cols_(atlas.rgb.cols), atlas_rows_(atlas.rgb.rows), stride_(stride),
      origin_(origin), factor_(static_cast<float>(o.temporal_factor)),
      weight_(static_cast<float>(o.temporal_weight)), drift_squared_(o.temporal_drift * o.temporal_drift) {
  const cv::Size size = gb.size();
  const std::size_t n = static_cast<std::size_t>(size.width) * size.height;
  index_.assign(n, -1);
  point_.assign(n, cv::Vec2f(-1.f, -1.f));
  carried_anchor_.assign(n, cv::Vec2f(-1.f, -1.f));
  previous_.assign(n, std::numeric_limits<float>::quiet_NaN());
  offsets_.assign(n, cv::Vec2f(0.f, 0.f));
  anchors_.assign(n, cv::Vec2f(-1.f, -1.f));
  kept_.assign(n, 0);
  if (!given) return;
  const FrameHistory& history = *given;
  check_history(history, size);
  const bool band_pass = o.silhouette && !gb.nearest.empty();
  if (band_pass) {
    follow_index_.assign(n, -1);
    follow_point_.assign(n, cv::Vec2f(-1.f, -1.f));
    follow_anchor_.assign(n, cv::Vec2f(-1.f, -1.f));
  }
  // W_q: the previous output's luminance warped back along the motion (bilinear, as the warping error).
  cv::Mat luma(history.rgb.size(), CV_32F);
  for (int y = 0; y < luma.rows; ++y)
    for (int x = 0; x < luma.cols; ++x) luma.at<float>(y, x) = luminance(history.rgb.at<cv::Vec3b>(y, x));
  const ss::motion::Warped warped = ss::motion::warp(luma, history.motion, ss::motion::Interpolation::Linear);
  const cv::Size before = history.rgb.size();
  const cv::Mat& mask = gb.mask;
  const cv::Mat& nearest = gb.nearest;
  // The pixel of frame t whose area holds the landing point of (x, y) moved by `move`, and its
  // atlas point moved by the landing point's offset from that pixel's centre.
  const auto carry = [&](int x, int y, cv::Vec2f move, std::size_t q, std::vector<std::ptrdiff_t>& index,
                         std::vector<cv::Vec2f>& point, std::vector<cv::Vec2f>& anchor) {
    const double px = x + static_cast<double>(move[0]), py = y + static_cast<double>(move[1]);
    const double nx = std::floor(px + 0.5), ny = std::floor(py + 0.5);
    if (!(nx >= 0 && ny >= 0 && nx < before.width && ny < before.height)) return;
    const cv::Vec2f a = history.position.at<cv::Vec2f>(static_cast<int>(ny), static_cast<int>(nx));
    if (a[0] < 0) return;
    const cv::Vec2f carried(static_cast<float>(a[0] + (px - nx)), static_cast<float>(a[1] + (py - ny)));
    const float kx = std::floor(carried[0] + 0.5f), ky = std::floor(carried[1] + 0.5f);  // the nearest atlas pixel
    if (kx < 0 || ky < 0 || kx >= atlas.rgb.cols || ky >= atlas.rgb.rows) return;
    point[q] = carried;
    anchor[q] = history.anchor.at<cv::Vec2f>(static_cast<int>(ny), static_cast<int>(nx));
    index[q] = origin + static_cast<std::ptrdiff_t>(ky) * stride + static_cast<std::ptrdiff_t>(kx);
  };
  for (int y = 0; y < size.height; ++y) {
    const auto* m = history.motion.motion.ptr<cv::Vec2f>(y);
    const auto* dis = history.motion.disocclusion.ptr<std::uint8_t>(y);
    for (int x = 0; x < size.width; ++x) {
      const std::size_t q = static_cast<std::size_t>(y) * size.width + x;
      if (warped.valid.at<std::uint8_t>(y, x)) previous_[q] = warped.image.at<float>(y, x);
      if (!dis[x]) carry(x, y, m[x], q, index_, point_, carried_anchor_);
      // A band pixel (off the object, beside it) also carries the point of frame t's pixel that lay
      // as far out beside the surface point of its nearest silhouette pixel.
      cv::Vec2f move;
      const bool band = band_pass && !mask.at<std::uint8_t>(y, x) && nearest.at<cv::Vec2i>(y, x)[0] >= 0;
      if (band && silhouette_motion(history.motion, gb, x, y, move)) {
        carry(x, y, move, q, follow_index_, follow_point_, follow_anchor_);
      }
    }
  }
}

void Temporal::write(Result& res) const {
  const cv::Mat& source = res.source;
  res.position = cv::Mat(source.size(), CV_32FC2, cv::Scalar(-1, -1));
  res.anchor = cv::Mat(source.size(), CV_32FC2, cv::Scalar(-1, -1));
  res.kept_pixels = 0;
  for (int y = 0; y < source.rows; ++y) {
    for (int x = 0; x < source.cols; ++x) {
      const cv::Vec2i s = source.at<cv::Vec2i>(y, x);
      if (s[0] < 0) continue;
      const std::size_t q = static_cast<std::size_t>(y) * width_ + x;
      const cv::Vec2f o = offsets_[q];
      res.position.at<cv::Vec2f>(y, x) = {static_cast<float>(s[0]) + o[0], static_cast<float>(s[1]) + o[1]};
      res.anchor.at<cv::Vec2f>(y, x) = anchors_[q];
      res.kept_pixels += kept_[q];
    }
  }
}

}  // namespace ss::synth::detail
