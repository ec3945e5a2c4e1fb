// The targeted search's matchers in AVX-512F and AVX2 (included by matcher_kernels.dispatch.cpp
// only); the layout and the rounding are described in matcher_kernels.hpp.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

#include "matcher_kernels.hpp"

#if defined(__x86_64__) || defined(__i386__)
// GCC 12's AVX-512 intrinsics initialise their "undefined" operands from themselves, which
// -Wuninitialized reports at the header's lines once inlined (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif

namespace ss::synth::detail {

template <int W>
struct LaneShape {
  static constexpr int R = LaneAtlas::kLanes / W, G = (W + R - 1) / R, K = W * W;
  static constexpr int KC = (W / 2) * W + W / 2, GC = KC / (R * W), LC = KC % (R * W);
  static constexpr int valid(int g) { return std::min(R * W, K - g * R * W); }  // lanes of group g
};

#if defined(__x86_64__) || defined(__i386__)
#define SS_MATCHER_X86 1
#define SS_AVX512 __attribute__((target("avx512f"), always_inline)) inline
#define SS_AVX2 __attribute__((target("avx2"), always_inline)) inline

// The choice among the candidates scoring the minimum (bit k of eq, row-major, not all zero): the
// centre if it is one of them, else the first. Branch-free: which it is varies from pixel to pixel.
template <int W>
inline int pick_first_or_centre(std::uint64_t eq) {
  constexpr int kc = LaneShape<W>::KC;
  const int first = __builtin_ctzll(eq);
  return (eq >> kc) & 1u ? kc : first;
}

SS_AVX2 float hmin_avx2(__m256 v) {
  v = _mm256_min_ps(v, _mm256_permute2f128_ps(v, v, 1));
  v = _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0x4E));
  v = _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0xB1));
  return _mm256_cvtss_f32(v);
}

// The minimum of v's lanes in `mask` (the others count as +inf).
SS_AVX512 float hmin512(__mmask16 mask, __m512 v) {
  v = _mm512_mask_blend_ps(mask, _mm512_set1_ps(std::numeric_limits<float>::infinity()), v);
  v = _mm512_min_ps(v, _mm512_shuffle_f32x4(v, v, 0x4E));  // the two 256-bit halves swapped
  return hmin_avx2(_mm512_castps512_ps256(v));
}

template <int W>
constexpr __mmask16 lane_mask(int g) {
  return static_cast<__mmask16>((1u << LaneShape<W>::valid(g)) - 1u);
}

// Group g's sums over patch rows [r0, r1) added to `a`.
template <int W>
SS_AVX512 __m512 group512(__m512 a, int g, int r0, int r1, const float* l0, std::size_t lrow, const float* o0,
                          std::size_t orow, const float* w, int P) {
  const float* lg = l0 + static_cast<std::size_t>(g * LaneShape<W>::R) * lrow;
  for (int r = r0; r < r1; ++r) {
    const float* lr = lg + static_cast<std::size_t>(r) * lrow;
    const float* orr = o0 + static_cast<std::size_t>(r) * orow;
    for (int i = 0; i < P; ++i) {
      const __m512 d = _mm512_sub_ps(_mm512_load_ps(lr + 16 * i), _mm512_set1_ps(orr[i]));
      a = _mm512_add_ps(a, _mm512_mul_ps(_mm512_set1_ps(w[r * P + i]), _mm512_mul_ps(d, d)));
    }
  }
  return a;
}

template <int W, bool kEarly, int PT>
__attribute__((target("avx512f"))) int lum_best_avx512(const float* l0, std::size_t lrow, const float* o0,
                                                       std::size_t orow, const float* w, int P_) {
  const int P = PT > 0 ? PT : P_;  // PT > 0: the patch size known at compile time
  using S = LaneShape<W>;
  constexpr int G = S::G, R = S::R;
  const float kInf = std::numeric_limits<float>::infinity();
  __m512 acc[G];
  for (int g = 0; g < G; ++g) acc[g] = _mm512_setzero_ps();
  if constexpr (!kEarly || G == 1) {
    for (int r = 0; r < P; ++r) {
      const float* lr = l0 + static_cast<std::size_t>(r) * lrow;
      const float* orr = o0 + static_cast<std::size_t>(r) * orow;
      for (int i = 0; i < P; ++i) {
        const __m512 wv = _mm512_set1_ps(w[r * P + i]), vv = _mm512_set1_ps(orr[i]);
        for (int g = 0; g < G; ++g) {
          const __m512 d =
              _mm512_sub_ps(_mm512_load_ps(lr + static_cast<std::size_t>(g * R) * lrow + 16 * i), vv);
          acc[g] = _mm512_add_ps(acc[g], _mm512_mul_ps(wv, _mm512_mul_ps(d, d)));
        }
      }
    }
  } else {
    acc[S::GC] = group512<W>(acc[S::GC], S::GC, 0, P, l0, lrow, o0, orow, w, P);
    const __m512 bv = _mm512_set1_ps(hmin512(lane_mask<W>(S::GC), acc[S::GC]));
    for (int g = 0; g < G; ++g) {
      if (g == S::GC) continue;
      for (int r = 0; r < P; ++r) {
        acc[g] = group512<W>(acc[g], g, r, r + 1, l0, lrow, o0, orow, w, P);
        if (_mm512_mask_cmp_ps_mask(lane_mask<W>(g), acc[g], bv, _CMP_GT_OQ) == lane_mask<W>(g)) {
          acc[g] = _mm512_set1_ps(kInf);  // every candidate of the group already above the bound
          break;
        }
      }
    }
  }
  float m = kInf;
  for (int g = 0; g < G; ++g) m = std::min(m, hmin512(lane_mask<W>(g), acc[g]));
  const __m512 mv = _mm512_set1_ps(m);
  std::uint64_t eq = 0;  // bit k: candidate k scores the minimum (some candidate does)
  for (int g = 0; g < G; ++g) {
    eq |= std::uint64_t{_mm512_mask_cmp_ps_mask(lane_mask<W>(g), acc[g], mv, _CMP_EQ_OQ)} << (g * R * W);
  }
  return pick_first_or_centre<W>(eq);
}

// The same with 8-lane vectors: every group is two halves h = 2 g, 2 g + 1 (lanes 0-7, 8-15); a
// half without candidates is skipped.
template <int W>
constexpr int half_lanes(int h) {
  return std::clamp(LaneShape<W>::valid(h / 2) - 8 * (h % 2), 0, 8);
}


SS_AVX2 __m256 valid_avx2(int lanes) {
  return _mm256_castsi256_ps(
      _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
}

// Group g's sums (both halves) over patch rows [r0, r1).
template <int W>
SS_AVX2 void group256(__m256* acc, int g, int r0, int r1, const float* l0, std::size_t lrow, const float* o0,
                      std::size_t orow, const float* w, int P) {
  const float* lg = l0 + static_cast<std::size_t>(g * LaneShape<W>::R) * lrow;
  const bool second = half_lanes<W>(2 * g + 1) > 0;
  for (int r = r0; r < r1; ++r) {
    const float* lr = lg + static_cast<std::size_t>(r) * lrow;
    const float* orr = o0 + static_cast<std::size_t>(r) * orow;
    for (int i = 0; i < P; ++i) {
      const __m256 wv = _mm256_broadcast_ss(w + r * P + i), vv = _mm256_broadcast_ss(orr + i);
      const __m256 d0 = _mm256_sub_ps(_mm256_load_ps(lr + 16 * i), vv);
      acc[0] = _mm256_add_ps(acc[0], _mm256_mul_ps(wv, _mm256_mul_ps(d0, d0)));
      if (second) {
        const __m256 d1 = _mm256_sub_ps(_mm256_load_ps(lr + 16 * i + 8), vv);
        acc[1] = _mm256_add_ps(acc[1], _mm256_mul_ps(wv, _mm256_mul_ps(d1, d1)));
      }
    }
  }
}

template <int W, bool kEarly, int PT>
__attribute__((target("avx2"))) int lum_best_avx2(const float* l0, std::size_t lrow, const float* o0,
                                                 std::size_t orow, const float* w, int P_) {
  const int P = PT > 0 ? PT : P_;  // PT > 0: the patch size known at compile time
  using S = LaneShape<W>;
  constexpr int G = S::G, R = S::R, H = 2 * G;
  const __m256 inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  __m256 acc[H];
  for (int h = 0; h < H; ++h) acc[h] = _mm256_setzero_ps();
  if constexpr (!kEarly || G == 1) {
    for (int r = 0; r < P; ++r) {
      const float* lr = l0 + static_cast<std::size_t>(r) * lrow;
      const float* orr = o0 + static_cast<std::size_t>(r) * orow;
      for (int i = 0; i < P; ++i) {
        const __m256 wv = _mm256_broadcast_ss(w + r * P + i), vv = _mm256_broadcast_ss(orr + i);
        for (int h = 0; h < H; ++h) {
          if (half_lanes<W>(h) == 0) continue;
          const float* p = lr + static_cast<std::size_t>((h / 2) * R) * lrow + 16 * i + 8 * (h % 2);
          const __m256 d = _mm256_sub_ps(_mm256_load_ps(p), vv);
          acc[h] = _mm256_add_ps(acc[h], _mm256_mul_ps(wv, _mm256_mul_ps(d, d)));
        }
      }
    }
  } else {
    group256<W>(acc + 2 * S::GC, S::GC, 0, P, l0, lrow, o0, orow, w, P);
    float bound = hmin_avx2(_mm256_blendv_ps(inf, acc[2 * S::GC], valid_avx2(half_lanes<W>(2 * S::GC))));
    if (half_lanes<W>(2 * S::GC + 1) > 0) {
      bound = std::min(bound, hmin_avx2(_mm256_blendv_ps(inf, acc[2 * S::GC + 1],
                                                         valid_avx2(half_lanes<W>(2 * S::GC + 1)))));
    }
    const __m256 bv = _mm256_set1_ps(bound);
    for (int g = 0; g < G; ++g) {
      if (g == S::GC) continue;
      for (int r = 0; r < P; ++r) {
        group256<W>(acc + 2 * g, g, r, r + 1, l0, lrow, o0, orow, w, P);
        bool above = true;
        for (int h = 2 * g; h < 2 * g + 2; ++h) {
          const int n = half_lanes<W>(h);
          if (n == 0) continue;
          const int gt = _mm256_movemask_ps(_mm256_cmp_ps(acc[h], bv, _CMP_GT_OQ));
          above = above && (gt & ((1 << n) - 1)) == (1 << n) - 1;
        }
        if (above) {  // every candidate of the group already above the bound
          acc[2 * g] = acc[2 * g + 1] = inf;
          break;
        }
      }
    }
  }
  __m256 mv = inf;
  for (int h = 0; h < H; ++h) {
    if (half_lanes<W>(h) == 0) continue;
    acc[h] = _mm256_blendv_ps(inf, acc[h], valid_avx2(half_lanes<W>(h)));
    mv = _mm256_min_ps(mv, acc[h]);
  }
  mv = _mm256_set1_ps(hmin_avx2(mv));
  std::uint64_t eq = 0;  // bit k: candidate k scores the minimum (lanes without one hold +inf)
  for (int h = 0; h < H; ++h) {
    if (half_lanes<W>(h) == 0) continue;
    const auto bits = static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(acc[h], mv, _CMP_EQ_OQ)));
    eq |= std::uint64_t{bits} << ((h / 2) * R * W + 8 * (h % 2));
  }
  return pick_first_or_centre<W>(eq);
}
#endif

}  // namespace ss::synth::detail
