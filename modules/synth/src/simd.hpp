// Which vector code the matchers run (internal to ss_synth): the best this CPU has, or what
// SS_SYNTH_SIMD names ("scalar" = the portable lane code, "avx2", "avx512"; a name the CPU cannot
// run falls back to the next lower one). Read at every synthesize() call, so tests can switch it.
#pragma once

namespace ss::synth::detail {

enum class Simd { Scalar, Avx2, Avx512 };

Simd pick_simd();

}  // namespace ss::synth::detail
