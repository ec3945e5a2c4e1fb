// The coherent search's kernels, portable and AVX2 (included by coherent_kernels.dispatch.cpp
// only). Every AVX2 kernel rounds as its portable twin: the same float operations in the same
// order, no fused multiply-adds (the module is built with -ffp-contract=off).
#pragma once

#include <cstdint>
#include <limits>

#include "coherent_kernels.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SS_COHERENT_X86 1
#endif

namespace ss::synth::detail {

// ---- N(k): the lane sums ----
// acc_l += w' (d d) over the rows top to bottom, then the row's chunks left to right; then
// N = ((acc_0 + acc_4) + (acc_2 + acc_6)) + ((acc_1 + acc_5) + (acc_3 + acc_7)).

inline float lane_sum_scalar(const float* ai, std::ptrdiff_t stride, float sh, const Lanes& l) {
  float acc[kLanes] = {};
  for (int r = 0; r < l.rows; ++r) {
    for (int j = 0; j < l.chunks; ++j) {
      const float* ar = ai + r * stride + j * kLanes;
      const float* tr = l.output + r * l.output_stride + j * kLanes;
      const float* wr = l.weights + (r * l.chunks + j) * kLanes;
      for (int c = 0; c < kLanes; ++c) {
        const float d = (ar[c] + sh) - tr[c];
        acc[c] = acc[c] + wr[c] * (d * d);
      }
    }
  }
  return ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
}

inline void lane_sums_scalar(const float* a, std::ptrdiff_t stride, const std::ptrdiff_t* off, const float* sh, int n,
                             const Lanes& l, float* out) {
  for (int i = 0; i < n; ++i) out[i] = lane_sum_scalar(a + off[i], stride, sh[i], l);
}

#ifdef SS_COHERENT_X86
// ROWS > 0: one chunk per row and ROWS rows known at compile time (patches up to 7, unrolled);
// ROWS = 0: any `rows` x `chunks`.
template <int ROWS, bool SHIFT = true>
__attribute__((target("avx2"), always_inline)) inline float lane_sum_avx2(const float* ai, std::ptrdiff_t stride,
                                                                           float sh, const Lanes& l) {
  constexpr bool kFixed = ROWS > 0;
  const int R = kFixed ? ROWS : l.rows, C = kFixed ? 1 : l.chunks;
  // acc starts at +0; w (d d) >= +0, so the first chunk's products stand for 0 + w (d d).
  __m256 acc = _mm256_setzero_ps();
  const __m256 shv = _mm256_set1_ps(sh);
  for (int r = 0; r < R; ++r) {
    for (int j = 0; j < C; ++j) {
      const __m256 ar = _mm256_loadu_ps(ai + r * stride + j * kLanes);
      const __m256 d = _mm256_sub_ps(SHIFT ? _mm256_add_ps(ar, shv) : ar,
                                     _mm256_loadu_ps(l.output + r * l.output_stride + j * kLanes));
      const __m256 v = _mm256_mul_ps(_mm256_loadu_ps(l.weights + (r * C + j) * kLanes), _mm256_mul_ps(d, d));
      acc = r == 0 && j == 0 ? v : _mm256_add_ps(acc, v);
    }
  }
  // ((0 + 4) + (2 + 6)) + ((1 + 5) + (3 + 7)), as lane_sum_scalar.
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(acc), _mm256_extractf128_ps(acc, 1));
  const __m128 u = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(u, _mm_shuffle_ps(u, u, 1)));
}

// A last block of this many candidates or fewer is summed one by one (cheaper than eight lanes).
constexpr int kTailOneByOne = 4;

// Lanes 0 .. n - 1 (n from 1 to 3) of p read one by one, the others 0.
__attribute__((target("avx2"), always_inline)) inline __m256 left_lanes(const float* p, int n) {
  __m128 v = _mm_load_ss(p);
  if (n > 1) v = _mm_insert_ps(v, _mm_load_ss(p + 1), 0x10);
  if (n > 2) v = _mm_insert_ps(v, _mm_load_ss(p + 2), 0x20);
  return _mm256_insertf128_ps(_mm256_setzero_ps(), v, 0);
}

// N(k) of one candidate against the output's rows t (ROWS > 0: one chunk per row), as lane_sum_avx2.
template <int ROWS, bool SHIFT>
__attribute__((target("avx2"), always_inline)) inline float lane_sum_rows_avx2(const float* ai, std::ptrdiff_t stride,
                                                                                float sh, const __m256* t,
                                                                                const float* w) {
  __m256 acc = _mm256_setzero_ps();
  const __m256 shv = _mm256_set1_ps(sh);
  for (int r = 0; r < ROWS; ++r) {
    const __m256 ar = _mm256_loadu_ps(ai + r * stride);
    const __m256 d = _mm256_sub_ps(SHIFT ? _mm256_add_ps(ar, shv) : ar, t[r]);
    const __m256 v = _mm256_mul_ps(_mm256_loadu_ps(w + r * kLanes), _mm256_mul_ps(d, d));
    acc = r == 0 ? v : _mm256_add_ps(acc, v);
  }
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(acc), _mm256_extractf128_ps(acc, 1));
  const __m128 u = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(u, _mm_shuffle_ps(u, u, 1)));
}

// acc_l + acc_(l+4) of two candidates' lanes x and y: [x.lo, y.lo] + [x.hi, y.hi].
__attribute__((target("avx2"), always_inline)) inline __m256 add_halves(__m256 x, __m256 y) {
  return _mm256_add_ps(_mm256_permute2f128_ps(x, y, 0x20), _mm256_permute2f128_ps(x, y, 0x31));
}

// N(k) of 8 candidates at once (ROWS > 0: one chunk per row), the output's rows and the weights
// loaded once: each candidate's lanes as lane_sum_avx2's (d is taken as t - (a + s), the exact
// negation of (a + s) - t, so that the atlas read folds into the subtraction), then the eight
// trees ((0 + 4) + (2 + 6)) + ((1 + 5) + (3 + 7)) side by side: the halves of two candidates'
// lanes added, then the pairs and the quads within 128-bit lanes. Candidate j of the eight comes
// out in lane j. `off` and `sh` must hold 8 entries (those past the candidates: any valid offset).
template <int ROWS, bool SHIFT>
__attribute__((target("avx2"), always_inline)) inline __m256 lane_sums8_avx2(const float* a, std::ptrdiff_t stride,
                                                                             const std::ptrdiff_t* off, const float* sh,
                                                                             const __m256* t, const float* w) {
  static_assert(ROWS > 0);
  // Candidate j's lanes go to acc[slot(j)], so that the shuffles below leave it in lane j.
  constexpr int kSlot[kLanes] = {0, 2, 4, 6, 1, 3, 5, 7};
  __m256 acc[kLanes];
  for (int j = 0; j < kLanes; ++j) {
    const float* ai = a + off[j];
    __m256 s = _mm256_setzero_ps();
    const __m256 shv = _mm256_set1_ps(SHIFT ? sh[j] : 0.f);
    for (int r = 0; r < ROWS; ++r) {
      const __m256 ar = _mm256_loadu_ps(ai + r * stride);
      const __m256 d = _mm256_sub_ps(t[r], SHIFT ? _mm256_add_ps(ar, shv) : ar);
      const __m256 v = _mm256_mul_ps(_mm256_loadu_ps(w + r * kLanes), _mm256_mul_ps(d, d));
      s = r == 0 ? v : _mm256_add_ps(s, v);
    }
    acc[kSlot[j]] = s;
  }
  const __m256 s01 = add_halves(acc[0], acc[1]), s23 = add_halves(acc[2], acc[3]);
  const __m256 s45 = add_halves(acc[4], acc[5]), s67 = add_halves(acc[6], acc[7]);
  // (04 + 26) and (15 + 37): per 128-bit lane, candidates x and y of a pair of pairs.
  const __m256 u0 = _mm256_add_ps(_mm256_shuffle_ps(s01, s23, 0x44), _mm256_shuffle_ps(s01, s23, 0xee));
  const __m256 u1 = _mm256_add_ps(_mm256_shuffle_ps(s45, s67, 0x44), _mm256_shuffle_ps(s45, s67, 0xee));
  // (04 + 26) + (15 + 37).
  return _mm256_add_ps(_mm256_shuffle_ps(u0, u1, 0x88), _mm256_shuffle_ps(u0, u1, 0xdd));
}

template <int ROWS>
__attribute__((target("avx2"))) void lane_sums_avx2(const float* a, std::ptrdiff_t stride, const std::ptrdiff_t* off,
                                                    const float* sh, int n, const Lanes& l, float* out) {
  for (int i = 0; i < n; ++i) out[i] = lane_sum_avx2<ROWS>(a + off[i], stride, sh[i], l);
}
#endif

// ---- The winner among the object candidates ----
// As the definition: the first is the first best, another replaces it only when E(k) < best / f,
// best = E * f, with best / f kept for the two factors (only best / cf is read among the coherence
// candidates, only best after them). N(k) >= 0 and float addition is monotonic, so T(k) + N(k) >=
// T(k): a candidate with T(k) >= best / f cannot replace the best and its lane sums are skipped
// (exact). SHIFT = false when every shift is +-0 (the pixel's t_q is 0): Y_a + s = Y_a, the add is
// skipped.

template <bool SHIFT>
int pick_scalar(const Candidates& p, const Lanes& l) {
  const float *a = p.atlas, *ce = p.tone_costs, *sh = p.shifts;
  const std::ptrdiff_t* off = p.offsets;
  const std::ptrdiff_t stride = p.stride, pad = p.origin;
  const float cf = p.coherence_factor;
  const int n = p.count, nc = p.coherence_count;
  auto sum = [&](int i) { return lane_sum_scalar(a + (off[i] - pad), stride, SHIFT ? sh[i] : 0.f, l); };
  float lim1 = std::numeric_limits<float>::infinity(), limc = lim1;
  int b = -1;
  const int nt = p.temporal_count;
  const float tf = p.temporal_factor;
  float limt = lim1;
  for (int i = 0; i < nt; ++i) {  // the carried candidates (none in a still)
    if (!(ce[i] < limt)) continue;
    const float e = ce[i] + sum(i);
    if (e < limt) {
      lim1 = e * tf;
      limt = lim1 / tf;
      b = i;
    }
  }
  if (b >= 0) limc = lim1 / cf;
  for (int i = nt; i < nc; ++i) {
    if (!(ce[i] < limc)) continue;
    const float e = ce[i] + sum(i);
    if (e < limc) {
      lim1 = e * cf;
      limc = lim1 / cf;
      b = i;
    }
  }
  for (int i = nc; i < n; ++i) {
    if (!(ce[i] < lim1)) continue;
    const float e = ce[i] + sum(i);
    if (e < lim1) {
      lim1 = e;
      b = i;
    }
  }
  return b;
}

#ifdef SS_COHERENT_X86
// pick_scalar's choice with the AVX2 lane sums. Here every candidate's E(k) is summed first
// (independent sums, no branch on the limits) and the choice runs without branches on the float
// compares (the replacements are unpredictable); the same compares and values as pick_scalar, so
// the same winner (a candidate pick_scalar skips, T(k) >= best / f, fails E(k) < best / f too).
template <int ROWS, bool SHIFT>
__attribute__((target("avx2"))) int pick_avx2(const Candidates& p, const Lanes& l) {
  const float *a = p.atlas, *ce = p.tone_costs, *sh = p.shifts;
  const std::ptrdiff_t* off = p.offsets;
  const std::ptrdiff_t stride = p.stride, pad = p.origin;
  const int n = p.count, nc = p.coherence_count;
  const Lanes lanes = l;
  float* en = p.scores;
  if constexpr (ROWS > 0) {  // eight at a time: the tone costs, offsets and shifts have room past n
    __m256 t[ROWS];
    for (int r = 0; r < ROWS - 1; ++r) t[r] = _mm256_loadu_ps(lanes.output + r * lanes.output_stride);
    const float* last = lanes.output + (ROWS - 1) * lanes.output_stride;
    t[ROWS - 1] = lanes.last_taps > 0 ? left_lanes(last, lanes.last_taps) : _mm256_loadu_ps(last);
    const float* base = a - pad;
    int i = 0;
    for (; n - i > kTailOneByOne; i += kLanes) {
      const __m256 sums = lane_sums8_avx2<ROWS, SHIFT>(base, stride, off + i, sh + i, t, lanes.weights);
      _mm256_storeu_ps(en + i, _mm256_add_ps(_mm256_loadu_ps(ce + i), sums));
    }
    for (; i < n; ++i) {
      en[i] = ce[i] + lane_sum_rows_avx2<ROWS, SHIFT>(base + off[i], stride, SHIFT ? sh[i] : 0.f, t, lanes.weights);
    }
  } else {
    for (int i = 0; i < n; ++i) {
      en[i] = ce[i] + lane_sum_avx2<ROWS, SHIFT>(a + (off[i] - pad), stride, SHIFT ? sh[i] : 0.f, lanes);
    }
  }
  const __m128 cf = _mm_set_ss(p.coherence_factor);
  __m128 lim1 = _mm_set_ss(std::numeric_limits<float>::infinity()), limc = lim1;
  int b = -1;
  const int nt = p.temporal_count;
  if (nt > 0) {  // the carried candidates (none in a still), as the coherence ones with their factor
    const __m128 tf = _mm_set_ss(p.temporal_factor);
    __m128 limt = lim1;
    for (int i = 0; i < nt; ++i) {
      const __m128 e = _mm_load_ss(en + i);
      const __m128 r = _mm_cmplt_ss(e, limt);
      limt = _mm_blendv_ps(limt, _mm_div_ss(_mm_mul_ss(e, tf), tf), r);
      b = _mm_movemask_ps(r) & 1 ? i : b;
    }
    if (b >= 0) {
      lim1 = _mm_mul_ss(_mm_load_ss(en + b), tf);
      limc = _mm_div_ss(lim1, cf);
    }
  }
  for (int i = nt; i < nc; ++i) {  // only best / cf is read here; best = E(winner) cf after
    const __m128 e = _mm_load_ss(en + i);
    const __m128 r = _mm_cmplt_ss(e, limc);
    limc = _mm_blendv_ps(limc, _mm_div_ss(_mm_mul_ss(e, cf), cf), r);
    b = _mm_movemask_ps(r) & 1 ? i : b;
  }
  if (b >= nt) lim1 = _mm_mul_ss(_mm_load_ss(en + b), cf);
  if (nc < n) {
    // The window (factor 1): the sequential rule keeps the first of its smallest scores if that is
    // below best, so the minimum in lanes, then its first index. The lanes past n hold +inf.
    const __m256 iota = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7), inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
    auto block = [&](int i) __attribute__((target("avx2"))) {
      const __m256 inside = _mm256_cmp_ps(iota, _mm256_set1_ps(static_cast<float>(n - i)), _CMP_LT_OQ);
      return _mm256_blendv_ps(inf, _mm256_loadu_ps(en + i), inside);
    };
    __m256 m = inf;
    for (int i = nc; i < n; i += kLanes) m = _mm256_min_ps(m, block(i));
    m = _mm256_min_ps(m, _mm256_permute2f128_ps(m, m, 1));
    m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, 0x4e));
    m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, 0xb1));
    int first = nc;
    for (int i = nc; i < n; i += kLanes) {
      const int hits = _mm256_movemask_ps(_mm256_cmp_ps(block(i), m, _CMP_EQ_OQ));
      if (hits) {
        first = i + __builtin_ctz(static_cast<unsigned>(hits));
        break;
      }
    }
    b = _mm_comilt_ss(_mm256_castps256_ps128(m), lim1) ? first : b;
  }
  return b;
}
#endif

// ---- The coherence candidates, repeats left out ----
#ifdef SS_COHERENT_X86
// The sources left of q in its row, lanes 0 .. n - 1 (n = P, 1 or 2), read one by one so that the one
// just stored left of q is forwarded (a wider load waits until the store is written); the other
// lanes 0 (no tap reads them).
__attribute__((target("avx2"), always_inline)) inline __m256i last_row(const std::uint32_t* s, int n) {
  __m128i v = _mm_cvtsi32_si128(static_cast<int>(s[0]));
  if (n > 1) v = _mm_insert_epi32(v, static_cast<int>(s[1]), 1);
  return _mm256_zextsi128_si256(v);
}

__attribute__((target("avx512f,avx512cd"))) inline unsigned coherence_firsts_avx512(const CoherenceTaps& t,
                                                                                    const std::uint32_t* s,
                                                                                    std::uint32_t* candidates) {
  // Rows 0 and 1 in lanes 0-7 and 8-15, row 2 in 16-23 (masked loads: the lanes left out are not
  // read; q's row one source at a time, see last_row).
  __m512i lo = _mm512_maskz_loadu_epi32(0x00ff, s + t.rows[0]);
  lo = _mm512_mask_loadu_epi32(lo, 0xff00, s + t.rows[1] - 8);
  const __m512i hi = _mm512_maskz_mov_epi32(0x00ff, _mm512_castsi256_si512(last_row(s + t.rows[2], t.last_taps)));
  const __m512i index = _mm512_load_si512(t.index), steps = _mm512_load_si512(t.steps);
  const __m512i c = _mm512_sub_epi32(_mm512_permutex2var_epi32(lo, index, hi), steps);
  // A lane is a first occurrence when no earlier lane holds its value; the lanes past the taps
  // come later, so they change no earlier lane's answer.
  const __mmask16 taps = static_cast<__mmask16>((1u << t.count) - 1u);
  const __m512i earlier = _mm512_conflict_epi32(c);
  const __mmask16 first = _mm512_mask_testn_epi32_mask(taps, earlier, earlier);
  _mm512_storeu_si512(candidates, c);
  return first;
}

// AVX2 has no conflict detection: the lanes equal to the first tap's candidate are left out (in a
// chunk most taps continue the same one), then those equal to the next one kept (a chunk's edge
// continues two), the others go on in tap order; their repeats fail the stamp test.
__attribute__((target("avx2"))) inline unsigned coherence_firsts_avx2(const CoherenceTaps& t, const std::uint32_t* s,
                                                                      std::uint32_t* candidates) {
  auto row = [&](int r) __attribute__((target("avx2"))) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s + t.rows[r]));
  };
  const __m256i r0 = row(0), r1 = row(1), r2 = last_row(s + t.rows[2], t.last_taps), seven = _mm256_set1_epi32(7);
  __m256i c[2];
  for (int h = 0; h < 2; ++h) {  // taps 0-7, then 8-15
    const __m256i index = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.index + 8 * h));
    const __m256i lane = _mm256_and_si256(index, seven), which = _mm256_srli_epi32(index, 3);
    __m256i v = _mm256_permutevar8x32_epi32(r0, lane);
    v = _mm256_blendv_epi8(v, _mm256_permutevar8x32_epi32(r1, lane), _mm256_cmpeq_epi32(which, _mm256_set1_epi32(1)));
    v = _mm256_blendv_epi8(v, _mm256_permutevar8x32_epi32(r2, lane), _mm256_cmpeq_epi32(which, _mm256_set1_epi32(2)));
    c[h] = _mm256_sub_epi32(v, _mm256_load_si256(reinterpret_cast<const __m256i*>(t.steps + 8 * h)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(candidates + 8 * h), c[h]);
  }
  // The lanes (bit j for tap j) that hold value x.
  auto same = [&](__m256i x) __attribute__((target("avx2"))) {
    const auto lo = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(c[0], x))));
    const auto hi = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(c[1], x))));
    return lo | hi << 8;
  };
  const unsigned taps = (1u << t.count) - 1u;
  const unsigned keep = ((~same(_mm256_broadcastd_epi32(_mm256_castsi256_si128(c[0])))) & taps) | 1u;
  // The next one kept, j (without one, j = 15: only repeats of tap 0 or lanes past the taps hold
  // its value, and tap 0 stays).
  const int j = __builtin_ctz((keep & ~1u) | 0x8000u);
  const unsigned second = same(_mm256_set1_epi32(static_cast<int>(candidates[j])));
  return (((keep & ~second) | (1u << j)) & taps) | 1u;
}
#endif

// ---- T(k) and the tone shift ----

inline void tone_scalar(const ToneTerms& t, const float* gy, int n, float* ce, float* sh) {
  for (int i = 0; i < n; ++i) {
    const float g = gy[2 * i] - t.target_tone;
    const float s = -t.shift_fraction * g;
    const float f = (t.feedback_offset + gy[2 * i + 1] + s) * t.feedback_scale;
    ce[i] = t.tone_weight * g * g + t.feedback_weight * (f * f);
    sh[i] = s;
  }
}

#ifdef SS_COHERENT_X86
__attribute__((target("avx2"))) inline void tone_avx2(const ToneTerms& t, const float* gy, int n, float* ce,
                                                      float* sh) {
  const __m256 tq = _mm256_set1_ps(t.target_tone), nts = _mm256_set1_ps(-t.shift_fraction);
  const __m256 tw = _mm256_set1_ps(t.tone_weight), fb = _mm256_set1_ps(t.feedback_weight);
  const __m256 fa = _mm256_set1_ps(t.feedback_offset), finv = _mm256_set1_ps(t.feedback_scale);
  for (int i = 0; i < n; i += kLanes) {
    // Candidates 0-3 and 4-7 as pairs; the even (G_a) and odd (Y_a) floats come out in the order
    // 0 1 4 5 2 3 6 7, put back by the 64-bit permute.
    const __m256 v0 = _mm256_loadu_ps(gy + 2 * i), v1 = _mm256_loadu_ps(gy + 2 * i + 8);
    const __m256 gk = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(v0, v1, 0x88)), 0xd8));
    const __m256 yk = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(v0, v1, 0xdd)), 0xd8));
    const __m256 g = _mm256_sub_ps(gk, tq);
    const __m256 s = _mm256_mul_ps(nts, g);
    const __m256 f = _mm256_mul_ps(_mm256_add_ps(_mm256_add_ps(fa, yk), s), finv);
    _mm256_storeu_ps(ce + i, _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(tw, g), g), _mm256_mul_ps(fb, _mm256_mul_ps(f, f))));
    _mm256_storeu_ps(sh + i, s);
  }
}
#endif

}  // namespace ss::synth::detail
