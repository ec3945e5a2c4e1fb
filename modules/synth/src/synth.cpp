#include "ss/synth/synth.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <thread>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
// GCC 12's AVX-512 intrinsics initialise their "undefined" operands from themselves, which
// -Wuninitialized reports at the header's lines once inlined (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif

#ifdef __linux__
#include <climits>
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "ss/core/bilinear.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"
#include "ss/core/round.hpp"
#include "coherent.hpp"
#include "simd.hpp"

namespace ss::synth {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// C floats per pixel, padded by `pad` pixels on every side so that a patch around any image pixel
// can be read without bounds checks.
struct Plane {
  int w = 0, h = 0, pad = 0, C = 1;
  std::size_t row = 0;  // floats per padded row
  std::vector<float> data;

  // Rows are rounded up to whole 64-byte lines (so that threads drawing neighbouring rows share
  // no line but at its ends).
  Plane(int w_, int h_, int pad_, int C_, const float* fill)
      : w(w_), h(h_), pad(pad_), C(C_), row((static_cast<std::size_t>(w_ + 2 * pad_) * C_ + 15) / 16 * 16) {
    // Slack at the end: the portable luminance lanes read up to 7 floats past a window row (lanes
    // they then ignore), which at the last row would leave the array.
    data.resize(row * static_cast<std::size_t>(h + 2 * pad) + 8);
    std::fill(data.begin(), data.end(), fill[0]);
    if (C > 1) {
      for (int y = 0; y < h + 2 * pad; ++y) {
        float* r = data.data() + static_cast<std::size_t>(y) * row;
        for (int x = 0; x < w + 2 * pad; ++x) std::copy_n(fill, C, r + static_cast<std::size_t>(x) * C);
      }
    }
  }
  float* at(int x, int y) {
    return data.data() + static_cast<std::size_t>(y + pad) * row + static_cast<std::size_t>(x + pad) * C;
  }
  const float* at(int x, int y) const {
    return data.data() + static_cast<std::size_t>(y + pad) * row + static_cast<std::size_t>(x + pad) * C;
  }
};

template <int C>
void feature_of(const cv::Vec3b& p, float* f) {
  if constexpr (C == 1) {
    f[0] = luminance(p);
  } else {
    f[0] = p[0];
    f[1] = p[1];
    f[2] = p[2];
  }
}

template <int C>
void fill_plane(Plane& plane, const cv::Mat& rgb) {
  for (int y = 0; y < rgb.rows; ++y) {
    const auto* src = rgb.ptr<cv::Vec3b>(y);
    float* dst = plane.at(0, y);
    for (int x = 0; x < rgb.cols; ++x) feature_of<C>(src[x], dst + x * C);
  }
}


// ---- Vectorised luminance distances (x86: AVX-512F or AVX2, chosen at run time) ----
//
// Lanes are window candidates. For a window of W x W candidates (W = 3, 5 or 7) a lane group holds
// R = 16 / W whole window rows, lane l = (candidate row within the group) * W + column, so that the
// G = ceil(W / R) groups hold the W * W candidates in row-major order: candidate k = (row * W +
// column) is lane k % (R * W) of group k / (R * W). For W = 5: 15 candidates per group, 2 groups (the
// old layout, one 8-lane vector per window row, needed 5 vectors and left 3 of 8 lanes idle).
//
// A candidate group reads, at patch tap (r, i), the atlas pixels of R * W different positions; the
// LaneAtlas stores them next to each other: for every padded-plane position (x, y), 16 floats =
// the plane at (x + l % W, y + l / W), l < R * W (then paper colour). So every group load is one
// aligned 64-byte load. Every lane accumulates its candidate's sum in exactly the order of the
// definition (patch offsets row-major, sum += w * (d * d), separate roundings: the module is built
// with -ffp-contract=off so that no multiply-add is fused), so the distances are bit-identical to
// the scalar ones and so is the choice: the minimum m; the centre if it scores m, else the first
// candidate (row-major) that scores m; with no NaN among the distances that is the definition's
// "centre first, replaced only when strictly closer".
struct LaneAtlas {
  static constexpr int kLanes = 16;
  int W = 0, R = 0, G = 0;
  int wp = 0, hp = 0;      // positions: the padded plane's size
  std::size_t row = 0;     // floats per row of positions
  std::vector<float> buf;  // with room to align `base` to 64 bytes
  float* base = nullptr;

  LaneAtlas() = default;
  LaneAtlas(const Plane& p, int window, float fill) : W(window), R(kLanes / window), G((window + R - 1) / R) {
    wp = p.w + 2 * p.pad;
    hp = p.h + 2 * p.pad;
    row = static_cast<std::size_t>(wp) * kLanes;
    buf.resize(row * static_cast<std::size_t>(hp) + kLanes);
    auto addr = reinterpret_cast<std::uintptr_t>(buf.data());
    base = buf.data() + ((64 - addr % 64) % 64) / sizeof(float);
    std::fill(buf.begin(), buf.end(), fill);
    const float* src = p.data.data();  // padded plane, C = 1, row stride p.row
    for (int y = 0; y < hp; ++y) {
      for (int dy = 0; dy < R && y + dy < hp; ++dy) {
        const float* s = src + static_cast<std::size_t>(y + dy) * p.row;
        float* d = base + static_cast<std::size_t>(y) * row + static_cast<std::size_t>(dy) * W;
        for (int x = 0; x < wp; ++x, d += kLanes) {
          const int n = std::min(W, wp - x);
          for (int dx = 0; dx < n; ++dx) d[dx] = s[x + dx];
        }
      }
    }
  }
  // Position (x, y) in image coordinates of the plane (x, y >= -pad).
  const float* at(int x, int y, int pad) const {
    return base + static_cast<std::size_t>(y + pad) * row + static_cast<std::size_t>(x + pad) * kLanes;
  }
};

// Kernel arguments: `l0` = the LaneAtlas at the window's top-left candidate minus the patch
// half-size, `lrow` its row stride; `o0` = the output plane at the pixel minus the patch half-size,
// `orow` its row stride; `w` the P * P weights. Returns the chosen candidate k = row * W + column.
// kEarly: the centre's group is summed first; every other group stops as soon as all its
// candidates' partial sums exceed the best distance of the centre's group (sums of non-negative
// terms never decrease, so such a candidate cannot score the minimum; the choice is unchanged).
using LumBestFn = int (*)(const float*, std::size_t, const float*, std::size_t, const float*, int);

template <int W>
struct LaneShape {
  static constexpr int R = LaneAtlas::kLanes / W, G = (W + R - 1) / R, K = W * W;
  static constexpr int KC = (W / 2) * W + W / 2, GC = KC / (R * W), LC = KC % (R * W);
  static constexpr int valid(int g) { return std::min(R * W, K - g * R * W); }  // lanes of group g
};

#if defined(__x86_64__) || defined(__i386__)
#define SS_SYNTH_X86 1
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

// Which matcher runs: detail::pick_simd() (simd.hpp, defined at the end of this file).
// SS_SYNTH_EARLY=0/1 chooses the vector kernels without/with early termination (default: see
// kEarlyDefault and the README's measurement).
using detail::Simd;
using detail::pick_simd;

// The paper's 5 x 5 patch gets kernels with the patch size known at compile time (unrolled).
template <bool kEarly>
LumBestFn lum_kernel_for([[maybe_unused]] Simd simd, [[maybe_unused]] int win, [[maybe_unused]] int patch) {
#ifdef SS_SYNTH_X86
  const bool p5 = patch == 5;
  if (simd == Simd::Avx512) {
    switch (win) {
      case 3: return p5 ? &lum_best_avx512<3, kEarly, 5> : &lum_best_avx512<3, kEarly, 0>;
      case 5: return p5 ? &lum_best_avx512<5, kEarly, 5> : &lum_best_avx512<5, kEarly, 0>;
      case 7: return p5 ? &lum_best_avx512<7, kEarly, 5> : &lum_best_avx512<7, kEarly, 0>;
      default: return nullptr;
    }
  }
  if (simd == Simd::Avx2) {
    switch (win) {
      case 3: return p5 ? &lum_best_avx2<3, kEarly, 5> : &lum_best_avx2<3, kEarly, 0>;
      case 5: return p5 ? &lum_best_avx2<5, kEarly, 5> : &lum_best_avx2<5, kEarly, 0>;
      case 7: return p5 ? &lum_best_avx2<7, kEarly, 5> : &lum_best_avx2<7, kEarly, 0>;
      default: return nullptr;
    }
  }
#endif
  return nullptr;
}

constexpr bool kEarlyDefault = false;

// The vectorised luminance matcher for a window of `win` (odd) candidates per side, or nullptr
// (then the portable lane code runs, with the same result): windows 3, 5 and 7 on AVX2 or AVX-512F.
LumBestFn pick_lum_kernel(int win, int patch) {
  const Simd simd = pick_simd();
  const char* e = std::getenv("SS_SYNTH_EARLY");
  const bool early = e ? std::string_view(e) == "1" : kEarlyDefault;
  return early ? lum_kernel_for<true>(simd, win, patch) : lum_kernel_for<false>(simd, win, patch);
}

inline void cpu_relax() {
#ifdef SS_SYNTH_X86
  _mm_pause();
#endif
}

// Sleep while `a` holds `v` (or until woken); wake every thread sleeping on `a`. Linux futexes;
// elsewhere a yield.
void sleep_while(std::atomic<int>& a, int v) {
#ifdef __linux__
  static_assert(sizeof(std::atomic<int>) == sizeof(int));
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAIT_PRIVATE, v, nullptr, nullptr, 0);
#else
  (void)a;
  (void)v;
  std::this_thread::yield();
#endif
}
void wake_all([[maybe_unused]] std::atomic<int>& a) {
#ifdef __linux__
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#endif
}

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

std::vector<float> patch_weights(const Options& o) {
  std::vector<float> w;
  const int h = o.patch / 2;
  for (int dy = -h; dy <= h; ++dy) {
    for (int dx = -h; dx <= h; ++dx) {
      w.push_back(o.weighting == Weighting::Uniform
                      ? 1.f
                      : static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma))));
    }
  }
  return w;
}

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

// Everything one run shares.
template <int C>
struct Run {
  const StyleAtlas& atlas;
  const GBuffer& gb;
  const Options& o;
  Plane apl, opl;
  Matcher<C> matcher;
  cv::Mat& rgb;
  cv::Mat& source;
  int wh;
  double scale;  // inset * radius, as in StyleAtlas::normal_to_pixel

  Run(const StyleAtlas& a, const GBuffer& g, const Options& opt, const std::vector<float>& weights,
      const float* bg, cv::Mat& out_rgb, cv::Mat& src)
      : atlas(a), gb(g), o(opt),
        apl(a.rgb.cols, a.rgb.rows, opt.patch / 2, C, bg),
        opl(g.size().width, g.size().height, opt.patch / 2, C, bg),
        matcher(apl, opl, opt.patch, opt.window, weights), rgb(out_rgb), source(src), wh(opt.window / 2),
        scale(opt.inset * a.radius) {
    fill_plane<C>(apl, a.rgb);
    fill_plane<C>(opl, rgb);
    matcher.prepare(bg[0]);
  }

  cv::Point clamp_centre(cv::Point2d p) const {
    const long x = round_half_away(p.x), y = round_half_away(p.y);
    return {static_cast<int>(std::clamp<long>(x, wh, atlas.rgb.cols - 1 - wh)),
            static_cast<int>(std::clamp<long>(y, wh, atlas.rgb.rows - 1 - wh))};
  }

  void draw(int x, int y, cv::Point2d start, float* nb) {
    const cv::Point c = clamp_centre(start);
    const cv::Point b = matcher.best(x, y, c.x, c.y, nb);
    rgb.at<cv::Vec3b>(y, x) = atlas.rgb.at<cv::Vec3b>(b.y, b.x);
    source.at<cv::Vec2i>(y, x) = {b.x, b.y};
    std::copy_n(apl.at(b.x, b.y), C, opl.at(x, y));  // the feature of the pixel just copied
  }

  // atlas.normal_to_pixel(n, inset), inlined: the same double arithmetic.
  void draw_object(int x, int y, float* nb) {
    const cv::Vec3f& n = gb.normals.at<cv::Vec3f>(y, x);
    draw(x, y, {atlas.center.x + scale * double(n[0]), atlas.center.y - scale * double(n[1])}, nb);
  }

  // One sweep over the object in the chosen order.
  void sweep(int pass, int threads) {
    const int W = gb.mask.cols, H = gb.mask.rows;
    std::vector<float> nb(matcher.scratch_size());
    if (o.order == Order::Scanline && threads > 1 && H > 1) {
      sweep_wavefront(std::min(threads, H));
      return;
    }
    if (o.order == Order::Scanline) {
      for (int y = 0; y < H; ++y) {
        throw_if_cancelled();
        const auto* m = gb.mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < W; ++x) {
          if (m[x]) draw_object(x, y, nb.data());
        }
      }
    } else if (o.order == Order::Interval) {
      const int I = o.interval;
      for (int oy = 0; oy < I; ++oy) {
        for (int ox = 0; ox < I; ++ox) {
          throw_if_cancelled();
          for (int y = oy; y < H; y += I) {
            const auto* m = gb.mask.ptr<std::uint8_t>(y);
            for (int x = ox; x < W; x += I) {
              if (m[x]) draw_object(x, y, nb.data());
            }
          }
        }
      }
    } else {
      std::vector<cv::Point> pts;
      for (int y = 0; y < H; ++y) {
        const auto* m = gb.mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < W; ++x) {
          if (m[x]) pts.emplace_back(x, y);
        }
      }
      Rng rng = Rng::derived(o.seed, 1000 + static_cast<std::uint64_t>(pass));
      rng.shuffle(std::span<cv::Point>(pts));
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (i % 4096 == 0) throw_if_cancelled();
        draw_object(pts[i].x, pts[i].y, nb.data());
      }
    }
  }

  // Scan-line order on several threads with exactly the sequential result: row y may draw column x
  // once row y-1 has finished column x + patch/2, so every pixel sees the rows above finished and
  // the rows below untouched over its whole neighbourhood, as in the sequential sweep. Rows go to
  // the threads in turn. To keep the threads from fighting over cache lines, each row's progress
  // counter has a line of its own and is published every kStep columns, and a row waits until the
  // row above is kLag columns further ahead than it must be (so that it reads output lines the
  // other thread has finished writing). A waiting thread spins briefly, then sleeps until the row
  // above publishes (so that on a busy machine it gives its core away instead of spinning).
  static constexpr int kStep = 16, kLag = 32, kSpins = 256, kWakeAhead = 128;
  struct alignas(64) Progress {
    std::atomic<int> x{0};                      // columns finished
    std::atomic<int> wake_at{INT_MAX};          // the sleeping reader's wake-up column, if any
    void publish(int v) {
      x.store(v, std::memory_order_seq_cst);
      if (v >= wake_at.load(std::memory_order_seq_cst) && wake_at.exchange(INT_MAX) != INT_MAX) wake_all(x);
    }
    // Returns once x >= need (the reader of the row below is the only one who waits on x). Spins
    // briefly; then sleeps until x reaches `later` >= need, so that a thread that fell asleep on
    // a busy machine wakes with a batch of work instead of once per published step.
    int wait_for(int need, int later) {
      int v = x.load(std::memory_order_acquire);
      for (int spins = 0; v < need && spins < kSpins; ++spins) {
        cpu_relax();
        v = x.load(std::memory_order_acquire);
      }
      if (v >= need) return v;
      wake_at.store(later, std::memory_order_seq_cst);
      for (v = x.load(std::memory_order_seq_cst); v < later; v = x.load(std::memory_order_seq_cst)) {
        sleep_while(x, v);
      }
      return v;  // publish() has reset wake_at
    }
  };

  void sweep_wavefront(int T) {
    const int W = gb.mask.cols, H = gb.mask.rows, ph = o.patch / 2;
    std::vector<Progress> done(static_cast<std::size_t>(H));
    std::atomic<bool> stop{false};
    auto worker = [&](int t) {
      std::vector<float> nb(matcher.scratch_size());
      for (int y = t; y < H; y += T) {
        Progress& mine = done[static_cast<std::size_t>(y)];
        if (cancelled()) stop.store(true);
        if (stop.load(std::memory_order_relaxed)) {
          mine.publish(W);  // release the row below (its work is discarded)
          return;
        }
        const auto* m = gb.mask.ptr<std::uint8_t>(y);
        int above = y == 0 ? W : 0;
        for (int x0 = 0; x0 < W; x0 += kStep) {
          const int x1 = std::min(W, x0 + kStep);
          // Columns x0 .. x1-1 need the row above finished up to x1 - 1 + ph; ask for kLag more.
          const int need = std::min(W, x1 + ph + kLag);
          if (above < need) above = done[static_cast<std::size_t>(y - 1)].wait_for(need, std::min(W, need + kWakeAhead));
          for (int x = x0; x < x1; ++x) {
            if (m[x]) draw_object(x, y, nb.data());
          }
          mine.publish(x1);
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < T; ++t) pool.emplace_back(worker, t);
    worker(0);
    for (auto& th : pool) th.join();
    if (stop.load()) throw Cancelled();
  }

  std::int64_t silhouette(const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts) {
    std::vector<float> nb(matcher.scratch_size());
    for (std::size_t i = 0; i < band.size(); ++i) {
      if (i % 4096 == 0) throw_if_cancelled();
      const cv::Point q = band[i];
      draw(q.x, q.y, starts[i], nb.data());
    }
    return static_cast<std::int64_t>(band.size());
  }
};

template <int C>
void run_synthesis(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, Result& res,
                   const std::vector<cv::Point>& band, const std::vector<cv::Point2d>& starts) {
  float bg[3];
  feature_of<C>(atlas.background, bg);
  const auto t_planes = Clock::now();  // the planes and the kernels' atlas layout count as init
  Run<C> run(atlas, gb, o, patch_weights(o), bg, res.rgb, res.source);
  res.init_ms += ms_since(t_planes);
  const int threads = resolve_threads(o.threads);
  for (int pass = 0; pass < o.passes; ++pass) {
    auto t0 = Clock::now();
    run.sweep(pass, threads);
    res.synthesis_ms += ms_since(t0);
    if (o.silhouette) {
      t0 = Clock::now();
      res.band_pixels = run.silhouette(band, starts);
      res.silhouette_ms += ms_since(t0);
    }
  }
}

}  // namespace

cv::Point2d silhouette_start(const StyleAtlas& atlas, const GBuffer& gb, int x, int y) {
  const cv::Vec2i s = gb.nearest.at<cv::Vec2i>(y, x);
  const cv::Vec3f n = gb.normals.at<cv::Vec3f>(s[1], s[0]);
  double dx = n[0], dy = -n[1];  // screen direction, y down
  double len = std::hypot(dx, dy);
  if (len < 1e-6) {  // a silhouette pixel facing the viewer (one-pixel objects): use the band offset
    dx = x - s[0];
    dy = y - s[1];
    len = std::hypot(dx, dy);
  }
  dx /= len;
  dy /= len;
  const double rr = atlas.radius - 0.5;
  return {atlas.center.x + rr * dx + (x - s[0]), atlas.center.y + rr * dy + (y - s[1])};
}

std::vector<cv::Point> band_order(const GBuffer& gb) {
  std::vector<cv::Point> pts;
  for (int y = 0; y < gb.mask.rows; ++y) {
    const auto* near = gb.nearest.ptr<cv::Vec2i>(y);
    for (int x = 0; x < gb.mask.cols; ++x) {
      if (near[x][0] >= 0) pts.emplace_back(x, y);
    }
  }
  std::stable_sort(pts.begin(), pts.end(), [&](const cv::Point& a, const cv::Point& b) {
    return gb.band_distance.at<float>(a.y, a.x) < gb.band_distance.at<float>(b.y, b.x);
  });
  return pts;
}

Result synthesize(const StyleAtlas& atlas, const GBuffer& gb_in, const Options& o) {
  o.check();
  if (o.search == Search::FullFlann || o.search == Search::FullExact) {
    fail_arg("search", to_display(to_string(o.search)),
             "targeted or envmap here; full-image analogies run through ss::analogy::synthesize");
  }
  atlas.check();
  gb_in.check();
  const int amin = std::min(atlas.rgb.cols, atlas.rgb.rows);
  check_arg(o.window <= amin, "window", o.window,
            "at most the atlas's smaller side, " + std::to_string(amin) + " px");
  if (o.search == Search::Coherent) return detail::synthesize_coherent(atlas, gb_in, o);

  const auto t_init = Clock::now();
  GBuffer gb_local;
  const GBuffer* gbp = &gb_in;
  if (o.silhouette && o.search == Search::Targeted && (gb_in.nearest.empty() || gb_in.band != o.band)) {
    gb_local = gb_in;
    compute_silhouette_band(gb_local, o.band);
    gbp = &gb_local;
  }
  const GBuffer& gb = *gbp;
  const bool draw_band = o.silhouette && o.search == Search::Targeted;

  Result res;
  res.object_pixels = cv::countNonZero(gb.mask);
  const std::vector<cv::Point> band = draw_band ? band_order(gb) : std::vector<cv::Point>{};
  std::vector<cv::Point2d> starts(band.size());  // silhouette starts, computed once
  for (std::size_t i = 0; i < band.size(); ++i) starts[i] = silhouette_start(atlas, gb, band[i].x, band[i].y);

  // The initial image: lit sphere (or noise) on the object, the atlas at the silhouette start on
  // the band, the paper colour elsewhere.
  const cv::Vec3b bg = atlas.background;
  if (o.init == Init::Envmap) {
    res.initial = lit_sphere(atlas, gb, o.inset, bg);
    for (const cv::Point& q : band) {
      res.initial.at<cv::Vec3b>(q) = sample_bilinear(atlas.rgb, starts[&q - band.data()]);
    }
  } else {
    // Wei and Levoy's start: every pixel to be drawn holds a random atlas pixel.
    res.initial = cv::Mat(gb.size(), CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
    Rng rng(o.seed);
    auto random_pixel = [&] {
      const auto x = static_cast<int>(rng.below(static_cast<std::uint64_t>(atlas.rgb.cols)));
      const auto y = static_cast<int>(rng.below(static_cast<std::uint64_t>(atlas.rgb.rows)));
      return atlas.rgb.at<cv::Vec3b>(y, x);
    };
    for (int y = 0; y < gb.mask.rows; ++y) {
      for (int x = 0; x < gb.mask.cols; ++x) {
        if (gb.mask.at<std::uint8_t>(y, x)) res.initial.at<cv::Vec3b>(y, x) = random_pixel();
      }
    }
    for (const cv::Point& q : band) res.initial.at<cv::Vec3b>(q) = random_pixel();
  }
  res.coverage = gb.mask.clone();
  for (const cv::Point& q : band) res.coverage.at<std::uint8_t>(q) = 255;
  res.source = cv::Mat(gb.size(), CV_32SC2, cv::Scalar(-1, -1));
  res.rgb = res.initial.clone();
  res.init_ms = ms_since(t_init);

  if (o.search == Search::Envmap) {
    res.coverage = gb.mask.clone();
    // No synthesis: the object keeps its initial colours; the band is not drawn.
    for (const cv::Point& q : band) res.rgb.at<cv::Vec3b>(q) = bg;
    return res;
  }
  if (o.feature == Feature::Luminance) {
    run_synthesis<1>(atlas, gb, o, res, band, starts);
  } else {
    run_synthesis<3>(atlas, gb, o, res, band, starts);
  }
  return res;
}

Simd detail::pick_simd() {
  const char* force = std::getenv("SS_SYNTH_SIMD");
  const std::string_view f = force ? force : "";
#ifdef SS_SYNTH_X86
  if (f == "scalar") return Simd::Scalar;
  if (f != "avx2" && __builtin_cpu_supports("avx512f")) return Simd::Avx512;
  if (__builtin_cpu_supports("avx2")) return Simd::Avx2;
#endif
  return Simd::Scalar;
}

}  // namespace ss::synth
