// The coherent search's temporal terms (internal to ss_synth): what frame t + 1 takes from frame
// t's history (ss::synth::FrameHistory) for its candidates and scores. The terms are defined in
// the synth README ("Sequences"); the sweep calls this unit where it gathers and scores candidates
// and where it records the winner.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth::detail {

class Temporal {
 public:
  // `history` (null for a sequence's first frame: nothing carried) checked against the frame's
  // `size`; `stride` and `origin` place atlas pixel (x, y) at Y_a index origin + y stride + x.
  Temporal(const FrameHistory* history, const GBuffer& gb, const StyleAtlas& atlas, const Options& o,
           std::ptrdiff_t stride, std::ptrdiff_t origin);

  // The carried candidate of pixel q (y * width + x) as a Y_a index in `out` (room for
  // kMostCandidates): the atlas pixel nearest its carried point A_q; none when it has no carried
  // point or the window centre `centre` lies further than temporal_drift from the copy's anchor
  // (the normal has turned too far since the copy was made). Returns their count. Only the nearest:
  // offered the four around A_q, a pixel would take whichever scored best, and the texture would
  // jitter by up to a pixel from frame to frame where it should ride on the surface.
  // `left` and `up` are the Y_a indices the pixels left of and above q drew (-1: none drawn). Where
  // the surface stretches on screen, two neighbours' carried points lie less than a pixel apart and
  // round to one atlas pixel: copied twice, it would streak the grain along the motion. Then q is
  // offered the atlas pixel one step on from the neighbour's, along the atlas direction from its
  // carried point to q's: the texture stays 1:1 on screen and its offset from A_q is remembered.
  int candidates(std::size_t q, cv::Point2d centre, std::ptrdiff_t* out, std::ptrdiff_t left = -1,
                 std::ptrdiff_t up = -1) const {
    std::ptrdiff_t k = index_[q];
    if (k < 0) return 0;
    const double dx = static_cast<double>(carried_anchor_[q][0]) - centre.x;
    const double dy = static_cast<double>(carried_anchor_[q][1]) - centre.y;
    if (dx * dx + dy * dy > drift_squared_) return 0;
    if (k == left && q >= 1) k = step_on(k, q, q - 1);
    if (k == up && q >= static_cast<std::size_t>(width_)) k = step_on(k, q, q - static_cast<std::size_t>(width_));
    if (k < 0) return 0;
    out[0] = k;
    return 1;
  }
  // A silhouette-band pixel's carried candidates: the one of the same screen pixel (the backdrop
  // holds still), then the one carried with its nearest silhouette pixel: the motion of that
  // pixel's surface point (or of the first pixel inward, up to 3 px on, that frame t saw), so that
  // an outline keeps its ink beside the same part of the surface when the silhouette moves across
  // the backdrop. The band guide and the neighbourhood pick between them. No drift rule here: a
  // band pixel's window centre is its silhouette start, at the angle of its nearest silhouette
  // pixel's normal, which jumps by tens of atlas px along the rim between two frames where the
  // silhouette curves, however slowly the model turns; and a band copy is a mark of the screen
  // beside the object (an outline, the paper), not of a surface that turns away.
  int band_candidates(std::size_t q, std::ptrdiff_t* out) const {
    int n = 0;
    if (index_[q] >= 0) out[n++] = index_[q];
    const Follow* f = follow(q);
    if (!f) return n;  // a first frame, no band pass, or nothing carried with the silhouette
    const std::ptrdiff_t k = f->index;
    if (k >= 0 && !(n == 1 && out[0] == k)) out[n++] = k;
    return n;
  }
  // Which of a band pixel's carried candidates won (see band_candidates): its point and anchor.
  void kept_band(std::size_t q, cv::Point winner) {
    const std::ptrdiff_t k = origin_ + winner.y * stride_ + winner.x;
    const Follow* f = follow(q);
    const bool followed = f && f->index == k && index_[q] != k;
    const cv::Vec2f p = followed ? f->point : point_[q];
    offsets_[q] = {p[0] - static_cast<float>(winner.x), p[1] - static_cast<float>(winner.y)};
    anchors_[q] = followed ? f->anchor : carried_anchor_[q];
    kept_[q] = 1;
  }
  static constexpr int kMostCandidates = 2;  // a band pixel's two
  float factor() const { return factor_; }

  // Adds the temporal guide temporal_weight (Y_a(k) + s - W_q)^2 to the costs of pixel q's `count`
  // candidates, from their (G_a, Y_a) pairs and shifts; nothing where W_q is not defined.
  void add_guide(std::size_t q, const float* pairs, const float* shifts, int count, float* costs) const {
    if (weight_ == 0.f) return;
    const float w = previous(q);
    if (std::isnan(w)) return;
    for (int i = 0; i < count; ++i) {
      const float d = (pairs[2 * i + 1] + shifts[i]) - w;
      costs[i] = costs[i] + weight_ * (d * d);
    }
  }
  // What a band pixel q at band distance `b` is held to (NaN: nothing): W_q where the pixel of
  // frame t it reads copied an atlas pixel at that band distance (outside the disc, within
  // kSameDistance), else the luminance carried with its nearest silhouette pixel where that one
  // did. Held only to a copy of the band at its own distance, an outline keeps its ink where the
  // silhouette moves over the backdrop (held to W_q alone, the paper there, it fades), and a pixel
  // that joins or leaves the band is not held to the other side's colour.
  float band_target(std::size_t q, float b) const;
  // The band guide temporal_band_weight (y - target)^2 of a band candidate of luminance `y`.
  float band_guide(float target, float y) const {
    if (std::isnan(target)) return 0.f;
    const float d = y - target;
    return band_weight_ * (d * d);
  }

  // Pixel q's winner: a carried candidate, atlas pixel `winner` (the copy still stands for A_q, and
  // keeps its anchor), a coherence candidate continuing pixel `from` (its offset from its source
  // inherited), or another (offset 0); a new copy is anchored at the pixel's window centre `centre`.
  void kept(std::size_t q, cv::Point winner) {
    const cv::Vec2f p = point_[q];
    offsets_[q] = {p[0] - static_cast<float>(winner.x), p[1] - static_cast<float>(winner.y)};
    anchors_[q] = carried_anchor_[q];
    kept_[q] = 1;
  }
  void continued(std::size_t q, std::size_t from, cv::Point2d centre) {
    offsets_[q] = offsets_[from];
    anchors_[q] = cv::Vec2f(static_cast<float>(centre.x), static_cast<float>(centre.y));
    kept_[q] = 0;
  }
  void fresh(std::size_t q, cv::Point2d centre) {
    offsets_[q] = {0.f, 0.f};
    anchors_[q] = cv::Vec2f(static_cast<float>(centre.x), static_cast<float>(centre.y));
    kept_[q] = 0;
  }

  // Result::position and Result::anchor of the drawn pixels (those with a source), and how many of
  // them kept the carried candidate.
  void write(Result& res) const;

 private:
  // Atlas pixel k (the one neighbour n drew) moved one pixel along the larger component of A_q -
  // A_n; -1 when n has no carried point, the points coincide or the step leaves the atlas.
  std::ptrdiff_t step_on(std::ptrdiff_t k, std::size_t q, std::size_t n) const {
    if (index_[n] < 0) return -1;
    const float ax = point_[q][0] - point_[n][0], ay = point_[q][1] - point_[n][1];
    if (ax == 0.f && ay == 0.f) return -1;
    const std::ptrdiff_t x = (k - origin_) % stride_, y = (k - origin_) / stride_;
    const bool along_x = std::abs(ax) >= std::abs(ay);
    const std::ptrdiff_t nx = x + (along_x ? (ax > 0 ? 1 : -1) : 0), ny = y + (along_x ? 0 : (ay > 0 ? 1 : -1));
    if (nx < 0 || ny < 0 || nx >= atlas_cols_ || ny >= atlas_rows_) return -1;
    return origin_ + ny * stride_ + nx;
  }

  // W_q: frame t's luminance (ss::luminance of its pixels) warped back along the motion, bilinear
  // as ss::motion::warp reads it (the warping error's reader); NaN where disoccluded or off frame
  // t. Made where it is read (the band's pixels, and the object's with a temporal_weight), from
  // the four taps' pixels: a whole luminance image of frame t would be mostly the backdrop's.
  float previous(std::size_t q) const;
  // The same at pixel (x, y) of motion `m` (the motion's reading at that pixel), for a caller that
  // has read them; only with a history (band_target: its band follows only with one).
  float previous(int x, int y, cv::Vec2f m) const;
  // Frame t's luminance at (qx, qy), bilinear; NaN off the image.
  float sample(double qx, double qy) const;

  int width_, atlas_cols_, atlas_rows_;
  std::ptrdiff_t stride_, origin_;
  const FrameHistory* history_ = nullptr;
  cv::Point2d atlas_center_;
  double atlas_radius_;
  float factor_, weight_, band_weight_;
  double drift_squared_;
  std::vector<std::ptrdiff_t> index_;  // per pixel: Y_a index of the atlas pixel nearest A_q, or -1 when none
  std::vector<cv::Vec2f> point_;       // per pixel: the carried atlas point A_q
  std::vector<cv::Vec2f> carried_anchor_;  // per pixel: the carried copy's anchor
  std::vector<cv::Vec2f> offsets_;     // per pixel of this frame: position - source
  std::vector<cv::Vec2f> anchors_;     // per pixel of this frame: its copy's anchor
  std::vector<std::uint8_t> kept_;     // per pixel of this frame: 1 where the carried candidate won
  // What a band pixel off the object carries with its nearest silhouette pixel (band_candidates,
  // kept_band, band_target): the candidate, atlas point and anchor, as index_, point_ and
  // carried_anchor_; the luminance carried (bilinear, NaN where none) and the copied_distance of
  // its landing point. One for each band pixel whose silhouette's motion is known: a few percent of
  // the pixels, so not tables of the image's size, whose fills were a fifth of the carry's time.
  struct Follow {
    std::ptrdiff_t index = -1;
    cv::Vec2f point{-1.f, -1.f}, anchor{-1.f, -1.f};
    float previous = std::numeric_limits<float>::quiet_NaN(), distance = std::numeric_limits<float>::quiet_NaN();
  };
  std::vector<std::int32_t> follow_slot_;  // per pixel (with a band pass): its Follow in follows_, -1 for none
  std::vector<Follow> follows_;
  const Follow* follow(std::size_t q) const {
    if (follow_slot_.empty()) return nullptr;
    const std::int32_t slot = follow_slot_[q];
    return slot < 0 ? nullptr : &follows_[static_cast<std::size_t>(slot)];
  }
  // The band distance of the atlas pixel that frame t's pixel nearest (px, py) copied (its distance
  // outside the disc's radius); NaN where it copied none or one inside the disc. A band pixel b px
  // out copies about b - 0.5 px out (band_rim_radius), so kSameDistance about b takes copies from
  // 0.25 px nearer to 1.25 px further than its own place (a window centred on it, measured:
  // docs/results.md). Read for inner-band pixels too, where they land on frame t's band.
  float copied_distance(double px, double py) const;
  static constexpr float kSameDistance = 0.75f;  // px: a copy at the band pixel's distance
};

}  // namespace ss::synth::detail
