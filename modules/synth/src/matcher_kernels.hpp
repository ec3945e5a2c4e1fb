// The targeted search's vector matchers (internal to ss_synth): BESTMATCH on luminance for windows
// of 3, 5 and 7 candidates per side, in AVX-512F or AVX2 (matcher_kernels.simd.hpp), chosen by
// matcher_kernels.dispatch.cpp; the portable lane code in matcher.hpp gives the same result.
//
// Lanes are window candidates. For a window of W x W candidates a lane group holds R = 16 / W whole
// window rows, lane l = (candidate row within the group) * W + column, so that the G = ceil(W / R)
// groups hold the W * W candidates in row-major order: candidate k = (row * W + column) is lane
// k % (R * W) of group k / (R * W). For W = 5: 15 candidates per group, 2 groups.
//
// Every lane accumulates its candidate's sum in exactly the order of the definition (patch offsets
// row-major, sum += w * (d * d), separate roundings: no multiply-add is fused), so the distances
// are bit-identical to the scalar ones and so is the choice: the minimum m; the centre if it
// scores m, else the first candidate (row-major) that scores m; with no NaN among the distances
// that is the definition's "centre first, replaced only when strictly closer".
#pragma once

#include <cstddef>
#include <vector>

#include "plane.hpp"

namespace ss::synth::detail {

// The atlas in the kernels' layout. A candidate group reads, at patch tap (r, i), the atlas pixels
// of R * W different positions; they are stored next to each other: for every padded-plane
// position (x, y), 16 floats = the plane at (x + l % W, y + l / W), l < R * W (then the fill). So
// every group load is one aligned 64-byte load.
struct LaneAtlas {
  static constexpr int kLanes = 16;
  int window = 0, rows_per_group = 0, groups = 0;
  int positions_wide = 0, positions_high = 0;  // the padded plane's size
  std::size_t row = 0;                         // floats per row of positions
  std::vector<float> storage;                  // with room to align `base` to 64 bytes
  float* base = nullptr;

  LaneAtlas() = default;
  // From a one-channel padded plane.
  LaneAtlas(const Plane& plane, int window, float fill);
  // Position (x, y) in image coordinates of the plane (x, y >= -pad).
  const float* at(int x, int y, int pad) const {
    return base + static_cast<std::size_t>(y + pad) * row + static_cast<std::size_t>(x + pad) * kLanes;
  }
};

// Kernel arguments: the LaneAtlas at the window's top-left candidate minus the patch half-size and
// its row stride; the output plane at the pixel minus the patch half-size and its row stride; the
// P * P weights; P. Returns the chosen candidate k = row * W + column.
using LumBestFn = int (*)(const float* lanes, std::size_t lanes_row, const float* output, std::size_t output_row,
                          const float* weights, int patch);

// The vectorised luminance matcher for a window of `window` (odd) candidates per side, or nullptr
// (then the portable lane code runs, with the same result): windows 3, 5 and 7 on AVX2 or AVX-512F
// as pick_simd() allows. SS_SYNTH_EARLY=1 picks the kernels with early termination (the centre's
// group is summed first; every other group stops as soon as all its candidates' partial sums
// exceed the centre group's best: sums of non-negative terms never decrease, so the choice is
// unchanged).
LumBestFn pick_lum_kernel(int window, int patch);

}  // namespace ss::synth::detail
