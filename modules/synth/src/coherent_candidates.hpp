// One pixel's candidate list in the coherent sweep (internal to ss_synth; the definitions are at
// the top of coherent.cpp): the carried candidates of a frame, the coherence candidates, then the
// window, first occurrences inside the disc, as Y_a indices with their (G_a, Y_a)
// pairs, and room for what the kernels write per candidate (T(k), shift, score). Each sweep thread
// has its own list and candidate stamps.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>

#include "coherent_atlas.hpp"
#include "coherent_kernels.hpp"
#include "coherent_neighbourhood.hpp"
#include "temporal.hpp"

namespace ss::synth::detail {

class CandidateList {
 public:
  // Room for `most` candidates (every one a pixel may try, rounded up to whole lane chunks: the
  // kernels read whole chunks, so the entries past a pixel's count hold valid indices and finite
  // values); `temporal`: a frame's list, which keeps the pixel each coherence candidate continues.
  // `window`: the window's size (odd).
  CandidateList(const AtlasTables& tables, const CandidateStamps& stamps, int window, std::size_t most, bool temporal)
      : offsets(most, tables.origin), pairs(2 * most, 0.f), shifts(most), costs(most), scores(most),
        froms(temporal ? most : 0, 0), tables_(tables), stamps_(stamps), half_(window / 2) {
    // The window's pixels (dx, dy) from its corner, row-major.
    for (int dy = -half_; dy <= half_; ++dy) {
      for (int dx = -half_; dx <= half_; ++dx) window_steps_.push_back((dy + half_) * tables.stride + (dx + half_));
    }
  }

  // Before a sweep: in pass 0 with a patch up to 5 and no carried candidates, the repeats among the
  // coherence candidates are left out in lanes (each would fail its stamp test) when every tap is
  // compared; `width` is the maps' row.
  void begin_sweep(const Neighbourhood& nb, int pass, bool coherence, bool temporal, int width, int P) {
    firsts_ = nullptr;
    const int T = nb.tap_count();
    if (pass != 0 || !coherence || temporal || T == 0 || T > CoherenceTaps::kMost || P > 2) return;
    firsts_ = pick_coherence_kernel();
    taps_ = {};
    taps_.count = T;
    taps_.last_taps = P;
    for (int r = 0; r < 3; ++r) taps_.rows[r] = static_cast<std::ptrdiff_t>(std::min(r, P) - P) * width - P;
    for (int j = 0; j < T; ++j) {
      const Neighbourhood::Tap& t = nb.tap(j);
      taps_.index[j] = kLanes * (t.dy + P) + t.dx + P;
      taps_.steps[j] = static_cast<std::int32_t>(nb.source_steps()[j]);
    }
  }

  // Pixel q's candidates in order, from index 0: in a frame with a history, the carried ones (drift
  // measured from `centre`; `drawn` and `sources` are the maps at index 0); with `coherence`,
  // source(q + o) - o for the compared taps; then the window around atlas pixel `window`. Returns
  // their count and, in `temporal_count` and `coherence_count`, where the first two kinds end.
  [[gnu::always_inline]] int list(std::size_t q, const Neighbourhood& nb, const Neighbourhood::Compared& compared,
                                  const std::uint8_t* drawn, const std::uint32_t* sources, int width, bool coherence,
                                  Temporal* temporal, cv::Point2d centre, cv::Point window, int& temporal_count,
                                  int& coherence_count) {
    int count = 0;
    const Adder add{stamps_.data(), stamps_.next(), offsets.data(), tables_.tone_and_luminance.data(), pairs.data(),
                    count};
    temporal_count = coherence_count = 0;
    continuing(add, q, nb, compared, drawn, sources, width, coherence, temporal, centre, temporal_count);
    coherence_count = count;
    list_window(add, window);
    return count;
  }

  // Per candidate: its Y_a index; its (G_a, Y_a) pair at 2i; its shift, T(k) and score (the
  // kernels'); in a frame, the pixel a coherence candidate continues.
  std::vector<std::ptrdiff_t> offsets;
  std::vector<float> pairs, shifts, costs, scores;
  std::vector<std::size_t> froms;

 private:
  // Appends Y_a index k (within P px of the atlas) unless it is outside the disc (kOutside) or
  // listed already, without a branch (unpredictable). Locals for what it reads and writes: stores
  // through the members would make the compiler reload them after each one.
  struct Adder {
    std::uint32_t* stamps;
    std::uint32_t tick;
    std::ptrdiff_t* offsets;
    const float* table_pairs;
    float* pairs;
    int& count;
    [[gnu::always_inline]] void operator()(std::ptrdiff_t k) const {
      const std::uint32_t stamp = stamps[k];
      stamps[k] = std::max(stamp, tick);
      offsets[count] = k;
      std::memcpy(pairs + 2 * count, table_pairs + 2 * k, 2 * sizeof(float));  // one 64-bit move
      count += stamp < tick ? 1 : 0;
    }
  };

  // The carried and coherence candidates.
  [[gnu::always_inline]] void continuing(const Adder& add, std::size_t q, const Neighbourhood& nb,
                                         const Neighbourhood::Compared& compared, const std::uint8_t* drawn,
                                         const std::uint32_t* sources, int width, bool coherence, Temporal* temporal,
                                         cv::Point2d centre, int& temporal_count) {
    if (temporal) {
      std::ptrdiff_t carried[Temporal::kMostCandidates];
      // The sources drawn left of and above q, in this sweep or the last (the coherence reads them too).
      const std::size_t w = static_cast<std::size_t>(width);
      const std::ptrdiff_t left = q % w > 0 && drawn[q - 1] ? static_cast<std::ptrdiff_t>(sources[q - 1]) : -1;
      const std::ptrdiff_t up = q >= w && drawn[q - w] ? static_cast<std::ptrdiff_t>(sources[q - w]) : -1;
      const int n = temporal->candidates(q, centre, carried, left, up);
      for (int i = 0; i < n; ++i) add(carried[i]);
    }
    temporal_count = add.count;
    if (!coherence) return;
    const std::uint32_t* at_q = sources + q;
    const std::ptrdiff_t *drawn_steps = nb.drawn_steps(), *source_steps = nb.source_steps();
    const int T = nb.tap_count();
    if (temporal) {  // with the pixel each continues, for its sub-pixel offset
      for (int i = 0; i < compared.count; ++i) {
        const int j = compared.count == T ? i : compared.taps[i];
        froms[static_cast<std::size_t>(add.count)] = q + static_cast<std::size_t>(drawn_steps[j]);
        add(static_cast<std::ptrdiff_t>(at_q[drawn_steps[j]]) - source_steps[j]);
      }
    } else if (compared.count == T && firsts_) {  // every tap, the repeats left out
      alignas(64) std::uint32_t candidates[CoherenceTaps::kMost];
      for (unsigned keep = firsts_(taps_, at_q, candidates); keep; keep &= keep - 1) {
        add(static_cast<std::ptrdiff_t>(candidates[__builtin_ctz(keep)]));
      }
    } else if (compared.count == T) {  // every tap
      for (int j = 0; j < T; ++j) add(static_cast<std::ptrdiff_t>(at_q[drawn_steps[j]]) - source_steps[j]);
    } else {
      for (int i = 0; i < compared.count; ++i) {
        const int j = compared.taps[i];
        add(static_cast<std::ptrdiff_t>(at_q[drawn_steps[j]]) - source_steps[j]);
      }
    }
  }

  // The window's atlas pixels around atlas pixel `window`, row-major. Where the whole window lies
  // inside the disc its pixels are listed without their stamp tests: a window pixel that repeats a
  // carried or coherence candidate k is then scored again, to the same E(k), and cannot win. At
  // k's turn either k became the best, best = E(k) f <= E(k) (f <= 1), or E(k) >= best / f >= best;
  // the best only falls after that; and a window candidate needs E(k) < best. So the winner is
  // the one of the list without repeats.
  [[gnu::always_inline]] void list_window(const Adder& add, cv::Point window) const {
    const std::ptrdiff_t corner = (window.y - half_) * tables_.stride + (window.x - half_) + tables_.origin;
    if (stamps_.window_inside()[corner]) {
      std::ptrdiff_t* offsets_at = add.offsets + add.count;
      float* pairs_at = add.pairs + 2 * add.count;
      const float* table_pairs = add.table_pairs;
      auto put = [&](int i, std::ptrdiff_t k) {
        offsets_at[i] = k;
        std::memcpy(pairs_at + 2 * i, table_pairs + 2 * k, 2 * sizeof(float));
      };
      if (half_ == 1) {  // the default's 3 x 3, unrolled
        const std::ptrdiff_t stride = tables_.stride;
        for (int r = 0; r < 3; ++r) {
          const std::ptrdiff_t row = corner + r * stride;
          put(3 * r, row);
          put(3 * r + 1, row + 1);
          put(3 * r + 2, row + 2);
        }
      } else {
        for (int i = 0; i < window_count_; ++i) put(i, corner + window_steps_[static_cast<std::size_t>(i)]);
      }
      add.count += window_count_;
      return;
    }
    if (half_ == 1) {  // the default's 3 x 3, unrolled
      const std::ptrdiff_t stride = tables_.stride;
      for (const std::ptrdiff_t row : {corner, corner + stride, corner + 2 * stride}) {
        add(row);
        add(row + 1);
        add(row + 2);
      }
    } else {
      for (const std::ptrdiff_t step : window_steps_) add(corner + step);
    }
  }

  const AtlasTables& tables_;
  CandidateStamps stamps_;  // this thread's copy
  CoherenceFn firsts_ = nullptr;  // the lanes' listing, with its taps' layout
  CoherenceTaps taps_{};
  int half_;                                   // the window's half size
  int window_count_ = (2 * half_ + 1) * (2 * half_ + 1);
  std::vector<std::ptrdiff_t> window_steps_;  // Y_a steps from the window's corner
};

}  // namespace ss::synth::detail
