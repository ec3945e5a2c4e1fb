// The choice of the targeted search's vector matcher (pick_simd(), SS_SYNTH_EARLY) and the atlas
// in the kernels' layout.
#include "matcher_kernels.hpp"

#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "matcher_kernels.simd.hpp"
#include "simd.hpp"

namespace ss::synth::detail {

LaneAtlas::LaneAtlas(const Plane& p, int window_, float fill)
    : window(window_), rows_per_group(kLanes / window_), groups((window_ + rows_per_group - 1) / rows_per_group) {
  const int W = window, R = rows_per_group;
  positions_wide = p.width + 2 * p.pad;
  positions_high = p.height + 2 * p.pad;
  const int wp = positions_wide, hp = positions_high;
  row = static_cast<std::size_t>(wp) * kLanes;
  storage.resize(row * static_cast<std::size_t>(hp) + kLanes);
  auto addr = reinterpret_cast<std::uintptr_t>(storage.data());
  base = storage.data() + ((64 - addr % 64) % 64) / sizeof(float);
  std::fill(storage.begin(), storage.end(), fill);
  const float* src = p.data.data();  // padded plane, one channel, row stride p.row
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

namespace {

// The paper's 5 x 5 patch gets kernels with the patch size known at compile time (unrolled).
template <bool kEarly>
LumBestFn lum_kernel_for([[maybe_unused]] Simd simd, [[maybe_unused]] int win, [[maybe_unused]] int patch) {
#ifdef SS_MATCHER_X86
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

// Early termination off by default (see the synth README's measurement).
constexpr bool kEarlyDefault = false;

}  // namespace

LumBestFn pick_lum_kernel(int window, int patch) {
  const Simd simd = pick_simd();
  const char* e = std::getenv("SS_SYNTH_EARLY");
  const bool early = e ? std::string_view(e) == "1" : kEarlyDefault;
  return early ? lum_kernel_for<true>(simd, window, patch) : lum_kernel_for<false>(simd, window, patch);
}

}  // namespace ss::synth::detail
