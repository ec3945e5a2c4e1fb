// BESTMATCH of the targeted search (internal to ss_synth): the window's best atlas pixel for an
// output pixel by the distance D of the definition in synth.hpp, on the vector matchers
// (matcher_kernels.hpp) for luminance when the CPU has them, else on the portable lane code here,
// with the same result.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/round.hpp"
#include "matcher_kernels.hpp"
#include "plane.hpp"

namespace ss::synth::detail {

// BESTMATCH over a padded atlas plane, against the current output plane.
template <int C>
class Matcher {
 public:
  Matcher(const Plane& atlas, const Plane& out, int patch, int window, std::vector<float> weights)
      : atlas_(atlas), output_(out), patch_(patch), patch_half_(patch / 2), window_half_(window / 2),
        weights_(std::move(weights)),
        lum_kernel_(C == 1 ? pick_lum_kernel(window, patch) : nullptr) {}

  // Once the atlas plane holds the atlas: its copy in the vector kernels' layout.
  void prepare(float fill) {
    if (!lum_kernel_) return;
    const int win = 2 * window_half_ + 1;
    lane_atlas_ = LaneAtlas(atlas_, win, fill);
    for (int k = 0; k < win * win; ++k) window_offsets_.emplace_back(k % win, k / win);
  }

  // Best atlas pixel for output pixel (qx, qy), window centred at atlas pixel (cx, cy) (already
  // clamped so that the window lies inside the atlas). `nb` is scratch of scratch_size() floats.
  cv::Point best(int qx, int qy, int cx, int cy, float* nb) const {
    if constexpr (C == 1) {
      if (lum_kernel_) return best_by_kernel(qx, qy, cx, cy);
    }
    const std::size_t prow = static_cast<std::size_t>(patch_) * C;
    for (int r = 0; r < patch_; ++r) {
      const float* src = output_.at(qx - patch_half_, qy - patch_half_ + r);
      std::copy(src, src + prow, nb + r * prow);
    }
    return best_of(cx, cy, nb);
  }

  // The same for a neighbourhood turned by `turn` radians (counter-clockwise on screen): the
  // atlas patch's offset o is compared with the output pixel at q + R(-turn) o, rounded to the
  // nearest pixel (and kept inside the padded plane), so that a start turned to another angle of
  // the rim meets the output's neighbourhood in the atlas's orientation.
  cv::Point best_turned(int qx, int qy, double turn, int cx, int cy, float* nb) const {
    const double c = std::cos(turn), s = std::sin(turn);
    const int pad = output_.pad;
    for (int r = 0; r < patch_; ++r) {
      for (int i = 0; i < patch_; ++i) {
        const double ax = i - patch_half_, ay = r - patch_half_;
        const long ox = round_half_away(c * ax - s * ay), oy = round_half_away(s * ax + c * ay);
        const int x = static_cast<int>(std::clamp<long>(qx + ox, -pad, output_.width - 1 + pad));
        const int y = static_cast<int>(std::clamp<long>(qy + oy, -pad, output_.height - 1 + pad));
        std::copy_n(output_.at(x, y), C, nb + (r * patch_ + i) * C);
      }
    }
    return best_of(cx, cy, nb);
  }

  static constexpr int kLanes = 8;  // candidates of one window row evaluated together
  std::size_t scratch_size() const {
    return static_cast<std::size_t>(patch_ * patch_ * C + (2 * window_half_ + 1) * (2 * window_half_ + 1));
  }

 private:
  // The window's best for the neighbourhood in `nb` (patch_ x patch_ features, row-major).
  cv::Point best_of(int cx, int cy, float* nb) const {
    if constexpr (C == 1) {
      return best_by_lanes(cx, cy, nb);
    } else {
      float best = distance(cx, cy, nb, std::numeric_limits<float>::infinity());
      cv::Point b(cx, cy);
      for (int dy = -window_half_; dy <= window_half_; ++dy) {
        for (int dx = -window_half_; dx <= window_half_; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const float d = distance(cx + dx, cy + dy, nb, best);
          if (d < best) {
            best = d;
            b = {cx + dx, cy + dy};
          }
        }
      }
      return b;
    }
  }

  // The run-time chosen kernel reads the atlas and output planes in place.
  cv::Point best_by_kernel(int qx, int qy, int cx, int cy) const {
    const int x0 = cx - window_half_, y0 = cy - window_half_;  // the window's top-left candidate
    const int k = lum_kernel_(lane_atlas_.at(x0 - patch_half_, y0 - patch_half_, patch_half_), lane_atlas_.row,
                              output_.at(qx - patch_half_, qy - patch_half_), output_.row, weights_.data(), patch_);
    const cv::Point offset = window_offsets_[static_cast<std::size_t>(k)];
    return {x0 + offset.x, y0 + offset.y};
  }

  // Luminance: the distances of all window candidates, kLanes neighbouring candidates of a window
  // row at a time (each lane accumulates its own sum in the same order as distance(), so the
  // result is bit-identical; the compiler vectorises across lanes), then the same selection as
  // the scalar path: the centre first, then strictly smaller distances in row-major order.
  cv::Point best_by_lanes(int cx, int cy, float* nb) const {
    const int win = 2 * window_half_ + 1;
    float* dist = nb + patch_ * patch_;  // the rest of the caller's scratch
    for (int dy = -window_half_; dy <= window_half_; ++dy) {
      for (int x0 = 0; x0 < win; x0 += kLanes) {
        float acc[kLanes] = {};
        const float* w = weights_.data();
        const float* v = nb;
        for (int r = 0; r < patch_; ++r) {
          const float* a = atlas_.at(cx - window_half_ + x0 - patch_half_, cy + dy - patch_half_ + r);
          for (int i = 0; i < patch_; ++i, ++w, ++v) {
            const float wi = *w, vi = *v;
            for (int j = 0; j < kLanes; ++j) {
              const float d = a[i + j] - vi;
              acc[j] += wi * (d * d);
            }
          }
        }
        const int n = std::min(kLanes, win - x0);
        for (int j = 0; j < n; ++j) dist[(dy + window_half_) * win + x0 + j] = acc[j];
      }
    }
    float best = dist[window_half_ * win + window_half_];
    cv::Point b(cx, cy);
    for (int k = 0; k < win * win; ++k) {
      if (dist[k] < best) {
        best = dist[k];
        b = {cx - window_half_ + k % win, cy - window_half_ + k / win};
      }
    }
    return b;
  }

  // The weighted distance, or a partial sum already above `limit` (then the candidate cannot win:
  // float sums of non-negative terms never decrease).
  float distance(int kx, int ky, const float* nb, float limit) const {
    float sum = 0.f;
    const float* w = weights_.data();
    for (int r = 0; r < patch_; ++r) {
      const float* a = atlas_.at(kx - patch_half_, ky - patch_half_ + r);
      for (int i = 0; i < patch_; ++i, ++w, a += C, nb += C) {
        if constexpr (C == 1) {
          const float d = a[0] - nb[0];
          sum += *w * (d * d);
        } else {
          const float d0 = a[0] - nb[0], d1 = a[1] - nb[1], d2 = a[2] - nb[2];
          sum += *w * (d0 * d0 + d1 * d1 + d2 * d2);
        }
      }
      if (sum > limit) return sum;
    }
    return sum;
  }

  const Plane& atlas_;
  const Plane& output_;
  int patch_, patch_half_, window_half_;
  std::vector<float> weights_;  // float(w(o)), row-major
  LumBestFn lum_kernel_;  // vectorised luminance matcher, or nullptr
  LaneAtlas lane_atlas_;       // the atlas in the vector kernels' layout (with lum_kernel_ only)
  std::vector<cv::Point> window_offsets_;  // candidate k's (column, row) in the window
};

}  // namespace ss::synth::detail
