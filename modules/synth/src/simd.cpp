#include "simd.hpp"

#include <cstdlib>
#include <string_view>

namespace ss::synth::detail {

Simd pick_simd() {
  const char* force = std::getenv("SS_SYNTH_SIMD");
  const std::string_view f = force ? force : "";
#if defined(__x86_64__) || defined(__i386__)
  if (f == "scalar") return Simd::Scalar;
  if (f != "avx2" && __builtin_cpu_supports("avx512f")) return Simd::Avx512;
  if (__builtin_cpu_supports("avx2")) return Simd::Avx2;
#endif
  (void)f;
  return Simd::Scalar;
}

}  // namespace ss::synth::detail
