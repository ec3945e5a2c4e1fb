// BESTMATCH of the targeted search (internal to ss_synth): the window's best atlas pixel for an
// output pixel by the distance D of the definition in synth.hpp, on the vector matchers
// (matcher_kernels.hpp) for luminance when the CPU has them, else on the portable lane code here,
// with the same result.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "matcher_kernels.hpp"
#include "plane.hpp"

namespace ss::synth::detail {

// BESTMATCH over a padded atlas plane, against the current output plane.
template <int C>
class Matcher {
 public:
  Matcher(const Plane& atlas, const Plane& out, int patch, int window, std::vector<float> weights)
      : atlas_(atlas), out_(out), P_(patch), ph_(patch / 2), wh_(window / 2), w_(std::move(weights)),
        lum_kernel_(C == 1 ? pick_lum_kernel(window, patch) : nullptr) {}

  // Once the atlas plane holds the atlas: its copy in the vector kernels' layout.
  void prepare(float fill) {
    if (!lum_kernel_) return;
    const int win = 2 * wh_ + 1;
    lanes_ = LaneAtlas(atlas_, win, fill);
    for (int k = 0; k < win * win; ++k) koff_.emplace_back(k % win, k / win);
  }

  // Best atlas pixel for output pixel (qx, qy), window centred at atlas pixel (cx, cy) (already
  // clamped so that the window lies inside the atlas). `nb` is scratch of scratch_size() floats.
  cv::Point best(int qx, int qy, int cx, int cy, float* nb) const {
    if constexpr (C == 1) {
      if (lum_kernel_) return best_by_kernel(qx, qy, cx, cy);
    }
    const std::size_t prow = static_cast<std::size_t>(P_) * C;
    for (int r = 0; r < P_; ++r) {
      const float* src = out_.at(qx - ph_, qy - ph_ + r);
      std::copy(src, src + prow, nb + r * prow);
    }
    if constexpr (C == 1) {
      return best_by_lanes(cx, cy, nb);
    } else {
      float best = distance(cx, cy, nb, std::numeric_limits<float>::infinity());
      cv::Point b(cx, cy);
      for (int dy = -wh_; dy <= wh_; ++dy) {
        for (int dx = -wh_; dx <= wh_; ++dx) {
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

  static constexpr int kLanes = 8;  // candidates of one window row evaluated together
  std::size_t scratch_size() const {
    return static_cast<std::size_t>(P_ * P_ * C + (2 * wh_ + 1) * (2 * wh_ + 1));
  }

 private:
  // The run-time chosen kernel reads the atlas and output planes in place.
  cv::Point best_by_kernel(int qx, int qy, int cx, int cy) const {
    const int k = lum_kernel_(lanes_.at(cx - wh_ - ph_, cy - wh_ - ph_, ph_), lanes_.row, out_.at(qx - ph_, qy - ph_),
                              out_.row, w_.data(), P_);
    return {cx - wh_ + koff_[static_cast<std::size_t>(k)].x, cy - wh_ + koff_[static_cast<std::size_t>(k)].y};
  }

  // Luminance: the distances of all window candidates, kLanes neighbouring candidates of a window
  // row at a time (each lane accumulates its own sum in the same order as distance(), so the
  // result is bit-identical; the compiler vectorises across lanes), then the same selection as
  // the scalar path: the centre first, then strictly smaller distances in row-major order.
  cv::Point best_by_lanes(int cx, int cy, float* nb) const {
    const int win = 2 * wh_ + 1;
    float* dist = nb + P_ * P_;  // the rest of the caller's scratch
    for (int dy = -wh_; dy <= wh_; ++dy) {
      for (int x0 = 0; x0 < win; x0 += kLanes) {
        float acc[kLanes] = {};
        const float* w = w_.data();
        const float* v = nb;
        for (int r = 0; r < P_; ++r) {
          const float* a = atlas_.at(cx - wh_ + x0 - ph_, cy + dy - ph_ + r);
          for (int i = 0; i < P_; ++i, ++w, ++v) {
            const float wi = *w, vi = *v;
            for (int j = 0; j < kLanes; ++j) {
              const float d = a[i + j] - vi;
              acc[j] += wi * (d * d);
            }
          }
        }
        const int n = std::min(kLanes, win - x0);
        for (int j = 0; j < n; ++j) dist[(dy + wh_) * win + x0 + j] = acc[j];
      }
    }
    float best = dist[wh_ * win + wh_];
    cv::Point b(cx, cy);
    for (int k = 0; k < win * win; ++k) {
      if (dist[k] < best) {
        best = dist[k];
        b = {cx - wh_ + k % win, cy - wh_ + k / win};
      }
    }
    return b;
  }

  // The weighted distance, or a partial sum already above `limit` (then the candidate cannot win:
  // float sums of non-negative terms never decrease).
  float distance(int kx, int ky, const float* nb, float limit) const {
    float sum = 0.f;
    const float* w = w_.data();
    for (int r = 0; r < P_; ++r) {
      const float* a = atlas_.at(kx - ph_, ky - ph_ + r);
      for (int i = 0; i < P_; ++i, ++w, a += C, nb += C) {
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
  const Plane& out_;
  int P_, ph_, wh_;
  std::vector<float> w_;  // patch weights, row-major
  LumBestFn lum_kernel_;  // vectorised luminance matcher, or nullptr
  LaneAtlas lanes_;       // the atlas in the vector kernels' layout (with lum_kernel_ only)
  std::vector<cv::Point> koff_;  // candidate k's (column, row) in the window
};

}  // namespace ss::synth::detail
