// The coherent search's vector kernels (internal to ss_synth): the lane sums N(k), the choice of
// the winner among the object candidates, and T(k) with the tone shift, each in a portable form and
// an AVX2 one with the same rounding (coherent_kernels.simd.hpp); coherent_kernels.dispatch.cpp
// picks them for the CPU and SS_SYNTH_SIMD. The definitions are at the top of coherent.cpp.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ss::synth::detail {

// Floats per lane chunk: a patch row is laid out in lanes dx = -P..P, padded with zero weights to
// whole chunks.
constexpr int kLanes = 8;

// The output's neighbourhood Y_o(q - P .. q + P) read in place: `output` its top-left, rows
// `output_stride` apart, each row's chunks left to right (the lanes past the patch and those not
// compared carry weight 0, so any finite value there adds exactly +0); `weights` the weights in
// `rows` x `chunks` chunks. `last_taps` > 0 (pass 0: q's row, of which only the P lanes left of q
// are compared): the AVX2 pick reads those lanes of the last row one by one and takes 0 for the
// others, so that the read of the pixel just drawn left of q is forwarded from its store (a wider
// load waits until the store is written).
struct Lanes {
  const float* output;
  std::ptrdiff_t output_stride;
  const float* weights;
  int rows, chunks;
  int last_taps = 0;
};

// N(k) for `count` candidates: candidate i's Y_a window (Y_a at (k.x - P, k.y - P)) starts at
// atlas + offsets[i], rows `stride` apart, shifted by shifts[i]; writes sums[i].
using LaneSumsFn = void (*)(const float* atlas, std::ptrdiff_t stride, const std::ptrdiff_t* offsets,
                            const float* shifts, int count, const Lanes& lanes, float* sums);

// The object candidates of one pixel, in order: candidate i has T(k) = tone_costs[i], its Y_a index
// offsets[i] (its window starts `origin` before it), shift shifts[i], and the factor
// temporal_factor for i < temporal_count (0 or 1: a frame's carried candidate), coherence_factor
// for i < coherence_count, 1 after (the window). `scores` has room for `count`.
struct Candidates {
  const float* atlas;
  std::ptrdiff_t stride, origin;
  const std::ptrdiff_t* offsets;
  const float *shifts, *tone_costs;
  int count, temporal_count, coherence_count;
  float temporal_factor, coherence_factor;
  float* scores;
};
// The winner's index as the definition picks it, or -1 when there is no candidate.
using PickFn = int (*)(const Candidates& candidates, const Lanes& lanes);

// T(k) and the shift of `count` candidates with position_weight 0, from their (G_a(k), Y_a(k))
// pairs: g = G_a(k) - target_tone, s = -shift_fraction g, f = (feedback_offset + Y_a(k) + s)
// feedback_scale, T = tone_weight g g + feedback_weight f f, in that order. The AVX2 kernel fills
// whole chunks: the pairs, costs and shifts have room for `count` rounded up to kLanes (finite
// values past `count`).
struct ToneTerms {
  float target_tone, shift_fraction, tone_weight, feedback_weight, feedback_offset, feedback_scale;
};
using ToneFn = void (*)(const ToneTerms& terms, const float* tone_and_luminance, int count, float* tone_costs,
                        float* shifts);

struct Kernels {
  LaneSumsFn sums;
  PickFn pick;
  ToneFn tone;
};

// The coherence candidates source(q + o) - o of a pixel in pass 0 whose taps are all compared, as
// the sweep tries them (in tap order), less the repeats: a patch up to 5 (at most 16 taps, 3 rows
// of 8 lanes). The source map is read row by row from q's row and the P rows above, from P px
// left of q; tap j lies at lane index[j] of those rows side by side (row dy + P at 8 (dy + P)),
// and its candidate is that source less steps[j].
struct CoherenceTaps {
  static constexpr int kMost = 16;
  alignas(64) std::int32_t index[kMost];
  alignas(64) std::int32_t steps[kMost];  // dy * atlas stride + dx
  std::ptrdiff_t rows[3];                  // from q, row dy = -P .. 0 (the last repeated for P < 2)
  int count;
  int last_taps;  // P: at patch 5, q's row is read one source at a time (forwarded from the store left
                  // of q); at patch 3 rows[1] is q's row too, read whole
};
// Writes the taps' candidates (Y_a indices, in tap order) to `candidates` (room for kMost) and
// returns the mask of those to try, bit j for tap j: the repeats left out; `sources_at_q` is the
// source map at q. AVX-512 leaves out every repeat, AVX2 those of the first tap's candidate and of
// the next one kept (the others then fail their stamp test): the same list.
using CoherenceFn = unsigned (*)(const CoherenceTaps& taps, const std::uint32_t* sources_at_q,
                                 std::uint32_t* candidates);
// AVX-512 (with conflict detection), AVX2, or nullptr (portable): the sweep then tries every tap.
CoherenceFn pick_coherence_kernel();

// The kernels for `rows` x `chunks` lanes (rows of one chunk, up to 7, get unrolled ones); `shift`:
// some candidate's shift may be other than +-0 (otherwise the add is skipped).
Kernels pick_kernels(int rows, int chunks, bool shift);

}  // namespace ss::synth::detail
