// The choice of the coherent search's kernels: AVX2 unless SS_SYNTH_SIMD=scalar or the CPU lacks it
// (simd.hpp), with the patch rows known at compile time for patches up to 7.
#include "coherent_kernels.hpp"

#include "coherent_kernels.simd.hpp"
#include "simd.hpp"

namespace ss::synth::detail {
namespace {

template <bool SHIFT>
Kernels pick_kernels_for(int rows, int chunks) {
#ifdef SS_COHERENT_X86
  if (pick_simd() != Simd::Scalar) {
    if (chunks == 1) {
      switch (rows) {
        case 1: return {&lane_sums_avx2<1>, &pick_avx2<1, SHIFT>, &tone_avx2};
        case 2: return {&lane_sums_avx2<2>, &pick_avx2<2, SHIFT>, &tone_avx2};
        case 3: return {&lane_sums_avx2<3>, &pick_avx2<3, SHIFT>, &tone_avx2};
        case 4: return {&lane_sums_avx2<4>, &pick_avx2<4, SHIFT>, &tone_avx2};
        case 5: return {&lane_sums_avx2<5>, &pick_avx2<5, SHIFT>, &tone_avx2};
        case 6: return {&lane_sums_avx2<6>, &pick_avx2<6, SHIFT>, &tone_avx2};
        case 7: return {&lane_sums_avx2<7>, &pick_avx2<7, SHIFT>, &tone_avx2};
        default: break;
      }
    }
    return {&lane_sums_avx2<0>, &pick_avx2<0, SHIFT>, &tone_avx2};
  }
#endif
  (void)rows;
  (void)chunks;
  return {&lane_sums_scalar, &pick_scalar<SHIFT>, &tone_scalar};
}

}  // namespace

CoherenceFn pick_coherence_kernel() {
#ifdef SS_COHERENT_X86
  const Simd simd = pick_simd();
  if (simd == Simd::Avx512 && __builtin_cpu_supports("avx512cd")) return &coherence_firsts_avx512;
  if (simd != Simd::Scalar) return &coherence_firsts_avx2;
#endif
  return nullptr;
}

Kernels pick_kernels(int rows, int chunks, bool shift) {
  return shift ? pick_kernels_for<true>(rows, chunks) : pick_kernels_for<false>(rows, chunks);
}

}  // namespace ss::synth::detail
