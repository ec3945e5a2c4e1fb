#include "temporal.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "ss/core/bilinear.hpp"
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
      origin_(origin), atlas_center_(atlas.center), atlas_radius_(atlas.radius), factor_(static_cast<float>(o.temporal_factor)),
      weight_(static_cast<float>(o.temporal_weight)),
      band_weight_(static_cast<float>(o.temporal_band_weight)), drift_squared_(o.temporal_drift * o.temporal_drift) {
  const cv::Size size = gb.size();
  const std::size_t n = static_cast<std::size_t>(size.width) * size.height;
  index_.assign(n, -1);
  point_.assign(n, cv::Vec2f(-1.f, -1.f));
  carried_anchor_.assign(n, cv::Vec2f(-1.f, -1.f));
  offsets_.assign(n, cv::Vec2f(0.f, 0.f));
  anchors_.assign(n, cv::Vec2f(-1.f, -1.f));
  kept_.assign(n, 0);
  if (!given) return;
  const FrameHistory& history = *given;
  check_history(history, size);
  history_ = given;
  const bool band_pass = o.silhouette && !gb.nearest.empty();
  if (band_pass) {  // follow_slot_ numbers the band's pixels in 32 bits
    check_arg(n <= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()), "frame size",
              static_cast<double>(n), "at most 2^31 - 1 pixels in a sequence's frame with a silhouette band");
    follow_slot_.assign(n, -1);
  }
  const cv::Size before = history.rgb.size();
  const cv::Mat& mask = gb.mask;
  const cv::Mat& nearest = gb.nearest;
  // The atlas point of frame t's pixel (ix, iy) moved by (dx, dy), the landing point's offset from
  // that pixel's centre, carried to pixel q.
  const auto take = [&](int ix, int iy, double dx, double dy, std::ptrdiff_t& index, cv::Vec2f& point,
                        cv::Vec2f& anchor) {
    const cv::Vec2f a = history.position.ptr<cv::Vec2f>(iy)[ix];
    if (a[0] < 0) return;
    const cv::Vec2f carried(static_cast<float>(a[0] + dx), static_cast<float>(a[1] + dy));
    const float kx = std::floor(carried[0] + 0.5f), ky = std::floor(carried[1] + 0.5f);  // the nearest atlas pixel
    if (kx < 0 || ky < 0 || kx >= atlas_cols_ || ky >= atlas_rows_) return;
    point = carried;
    anchor = history.anchor.ptr<cv::Vec2f>(iy)[ix];
    index = origin + static_cast<std::ptrdiff_t>(ky) * stride + static_cast<std::ptrdiff_t>(kx);
  };
  // The pixel of frame t whose area holds the landing point of (x, y) moved by `move`, and its
  // atlas point moved by the landing point's offset from that pixel's centre.
  const auto carry = [&](int x, int y, cv::Vec2f move, std::ptrdiff_t& index, cv::Vec2f& point, cv::Vec2f& anchor) {
    const double px = x + static_cast<double>(move[0]), py = y + static_cast<double>(move[1]);
    const double nx = std::floor(px + 0.5), ny = std::floor(py + 0.5);
    if (!(nx >= 0 && ny >= 0 && nx < before.width && ny < before.height)) return;
    take(static_cast<int>(nx), static_cast<int>(ny), px - nx, py - ny, index, point, anchor);
  };
  // Only the pixels frame t + 1 draws read what is carried: the object's (the sweep, and the
  // neighbours left of and above a pixel that step_on reads are drawn object pixels) and the band's
  // (gb.nearest set outside the object; the inner band lies on the object). The backdrop beyond the
  // band, most of the image, keeps the defaults above.
  for (int y = 0; y < size.height; ++y) {
    const auto* m = history.motion.motion.ptr<cv::Vec2f>(y);
    const auto* dis = history.motion.disocclusion.ptr<std::uint8_t>(y);
    const auto* inside = mask.ptr<std::uint8_t>(y);
    const auto* near = band_pass ? nearest.ptr<cv::Vec2i>(y) : nullptr;
    for (int x = 0; x < size.width; ++x) {
      const bool band = band_pass && !inside[x] && near[x][0] >= 0;
      if (!inside[x] && !band) continue;
      const std::size_t q = static_cast<std::size_t>(y) * size.width + x;
      if (!dis[x] && m[x][0] == 0.f && m[x][1] == 0.f) {
        // Still: the landing point is the pixel's own centre (carry's sums with a zero fraction).
        if (x < before.width && y < before.height) take(x, y, 0.0, 0.0, index_[q], point_[q], carried_anchor_[q]);
      } else if (!dis[x]) {
        carry(x, y, m[x], index_[q], point_[q], carried_anchor_[q]);
      }
      // A band pixel (off the object, beside it) also carries the point of frame t's pixel that lay
      // as far out beside the surface point of its nearest silhouette pixel, and its luminance.
      cv::Vec2f move;
      if (band && silhouette_motion(history.motion, gb, x, y, move)) {
        follow_slot_[q] = static_cast<std::int32_t>(follows_.size());
        Follow& f = follows_.emplace_back();
        carry(x, y, move, f.index, f.point, f.anchor);
        if (band_weight_ != 0.f) {  // the band guide's (band_target)
          const double qx = x + double(move[0]), qy = y + double(move[1]);
          f.previous = sample(qx, qy);
          if (!std::isnan(f.previous)) f.distance = copied_distance(qx, qy);
        }
      }
    }
  }
}

float Temporal::sample(double qx, double qy) const {
  // Frame t's luminance at its four taps, mixed as Bilinear::mix_rows mixes a luminance image's.
  const cv::Mat& rgb = history_->rgb;
  const double x_max = rgb.cols - 1, y_max = rgb.rows - 1;
  if (!(qx >= -0.5 && qx < x_max + 0.5 && qy >= -0.5 && qy < y_max + 0.5)) return std::numeric_limits<float>::quiet_NaN();
  const Bilinear taps(rgb.size(), {qx, qy});
  const auto* r0 = rgb.ptr<cv::Vec3b>(taps.row0());
  const auto* r1 = rgb.ptr<cv::Vec3b>(taps.row1());
  return static_cast<float>(taps.mix(luminance(r0[taps.col0()]), luminance(r0[taps.col1()]),
                                     luminance(r1[taps.col0()]), luminance(r1[taps.col1()])));
}

float Temporal::previous(std::size_t q) const {
  if (!history_) return std::numeric_limits<float>::quiet_NaN();
  const int x = static_cast<int>(q % static_cast<std::size_t>(width_)), y = static_cast<int>(q / static_cast<std::size_t>(width_));
  return previous(x, y, history_->motion.motion.at<cv::Vec2f>(y, x));
}

float Temporal::previous(int x, int y, cv::Vec2f m) const {
  if (history_->motion.disocclusion.at<std::uint8_t>(y, x)) return std::numeric_limits<float>::quiet_NaN();
  return sample(x + double(m[0]), y + double(m[1]));
}

float Temporal::copied_distance(double px, double py) const {
  constexpr float none = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat& source = history_->source;
  const double nx = std::floor(px + 0.5), ny = std::floor(py + 0.5);
  if (!(nx >= 0 && ny >= 0 && nx < source.cols && ny < source.rows)) return none;
  const cv::Vec2i k = source.at<cv::Vec2i>(static_cast<int>(ny), static_cast<int>(nx));
  if (k[0] < 0) return none;
  const double d = std::hypot(k[0] - atlas_center_.x, k[1] - atlas_center_.y) - atlas_radius_;
  return d > 0 ? static_cast<float>(d) : none;
}

float Temporal::band_target(std::size_t q, float b) const {
  constexpr float none = std::numeric_limits<float>::quiet_NaN();
  if (band_weight_ == 0.f || follow_slot_.empty()) return none;
  const int x = static_cast<int>(q % static_cast<std::size_t>(width_)), y = static_cast<int>(q / static_cast<std::size_t>(width_));
  const cv::Vec2f m = history_->motion.motion.at<cv::Vec2f>(y, x);
  const float w = previous(x, y, m);
  if (!std::isnan(w) && std::abs(copied_distance(x + double(m[0]), y + double(m[1])) - b) <= kSameDistance) return w;
  const Follow* f = follow(q);
  if (f && std::abs(f->distance - b) <= kSameDistance) return f->previous;
  return none;
}

void Temporal::write(Result& res) const {
  const cv::Mat& source = res.source;
  res.position = cv::Mat(source.size(), CV_32FC2);  // every pixel written below
  res.anchor = cv::Mat(source.size(), CV_32FC2);
  res.kept_pixels = 0;
  const cv::Vec2f none(-1.f, -1.f);
  for (int y = 0; y < source.rows; ++y) {
    const auto* s = source.ptr<cv::Vec2i>(y);
    auto* position = res.position.ptr<cv::Vec2f>(y);
    auto* anchor = res.anchor.ptr<cv::Vec2f>(y);
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    for (int x = 0; x < source.cols; ++x) {
      if (s[x][0] < 0) {
        position[x] = none;
        anchor[x] = none;
        continue;
      }
      const std::size_t q = row + x;
      const cv::Vec2f o = offsets_[q];
      position[x] = {static_cast<float>(s[x][0]) + o[0], static_cast<float>(s[x][1]) + o[1]};
      anchor[x] = anchors_[q];
      res.kept_pixels += kept_[q];
    }
  }
}

}  // namespace ss::synth::detail
