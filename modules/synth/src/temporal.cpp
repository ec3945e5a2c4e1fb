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

}  // namespace

Temporal::Temporal(const FrameHistory* given, cv::Size size, const StyleAtlas& atlas, const Options& o,
                   std::ptrdiff_t stride, std::ptrdiff_t origin)
    : width_(size.width), atlas_cols_(atlas.rgb.cols), atlas_rows_(atlas.rgb.rows), stride_(stride),
      origin_(origin), factor_(static_cast<float>(o.temporal_factor)),
      weight_(static_cast<float>(o.temporal_weight)), drift_squared_(o.temporal_drift * o.temporal_drift) {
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
  // W_q: the previous output's luminance warped back along the motion (bilinear, as the warping error).
  cv::Mat luma(history.rgb.size(), CV_32F);
  for (int y = 0; y < luma.rows; ++y)
    for (int x = 0; x < luma.cols; ++x) luma.at<float>(y, x) = luminance(history.rgb.at<cv::Vec3b>(y, x));
  const ss::motion::Warped warped = ss::motion::warp(luma, history.motion, ss::motion::Interpolation::Linear);
  const cv::Size before = history.rgb.size();
  for (int y = 0; y < size.height; ++y) {
    const auto* m = history.motion.motion.ptr<cv::Vec2f>(y);
    const auto* dis = history.motion.disocclusion.ptr<std::uint8_t>(y);
    for (int x = 0; x < size.width; ++x) {
      const std::size_t q = static_cast<std::size_t>(y) * size.width + x;
      if (warped.valid.at<std::uint8_t>(y, x)) previous_[q] = warped.image.at<float>(y, x);
      if (dis[x]) continue;
      // The pixel of frame t whose area holds the landing point, and its atlas point moved by the
      // landing point's offset from that pixel's centre.
      const double px = x + static_cast<double>(m[x][0]), py = y + static_cast<double>(m[x][1]);
      const double nx = std::floor(px + 0.5), ny = std::floor(py + 0.5);
      if (!(nx >= 0 && ny >= 0 && nx < before.width && ny < before.height)) continue;
      const cv::Vec2f a = history.position.at<cv::Vec2f>(static_cast<int>(ny), static_cast<int>(nx));
      if (a[0] < 0) continue;
      const cv::Vec2f carried(static_cast<float>(a[0] + (px - nx)), static_cast<float>(a[1] + (py - ny)));
      const float kx = std::floor(carried[0] + 0.5f), ky = std::floor(carried[1] + 0.5f);  // the nearest atlas pixel
      if (kx < 0 || ky < 0 || kx >= atlas.rgb.cols || ky >= atlas.rgb.rows) continue;
      point_[q] = carried;
      carried_anchor_[q] = history.anchor.at<cv::Vec2f>(static_cast<int>(ny), static_cast<int>(nx));
      index_[q] = origin + static_cast<std::ptrdiff_t>(ky) * stride + static_cast<std::ptrdiff_t>(kx);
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
