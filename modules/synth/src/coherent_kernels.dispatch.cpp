// The choice of the coherent search's kernels: AVX2 unless SS_SYNTH_SIMD=scalar or the CPU lacks it
// (simd.hpp), with the patch rows known at compile time for patches up to 7.
#include "coherent_kernels.hpp"

#include "coherent_kernels.simd.hpp"
#include "simd.hpp"

namespace ss::synth::detail {
namespace {

#ifdef SS_COHERENT_X86
template <int ROWS, bool SHIFT>
Kernels fixed_rows(int window) {
  return {&lane_sums_avx2<ROWS>, &pick_avx2<ROWS, SHIFT>, &tone_avx2,
          window == 3 ? &pick_bounded_avx2<ROWS, SHIFT, 3> : &pick_bounded_avx2<ROWS, SHIFT, 0>};
}
#endif

template <bool SHIFT>
Kernels pick_kernels_for(int rows, int chunks, int window) {
#ifdef SS_COHERENT_X86
  if (pick_simd() != Simd::Scalar) {
    if (chunks == 1) {
      switch (rows) {
        case 1: return fixed_rows<1, SHIFT>(window);
        case 2: return fixed_rows<2, SHIFT>(window);
        case 3: return fixed_rows<3, SHIFT>(window);
        case 4: return fixed_rows<4, SHIFT>(window);
        case 5: return fixed_rows<5, SHIFT>(window);
        case 6: return fixed_rows<6, SHIFT>(window);
        case 7: return fixed_rows<7, SHIFT>(window);
        default: break;
      }
    }
    return {&lane_sums_avx2<0>, &pick_avx2<0, SHIFT>, &tone_avx2};
  }
#endif
  (void)rows;
  (void)chunks;
  (void)window;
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

Kernels pick_kernels(int rows, int chunks, bool shift, int window) {
  return shift ? pick_kernels_for<true>(rows, chunks, window) : pick_kernels_for<false>(rows, chunks, window);
}

}  // namespace ss::synth::detail
