// The vector paths a test runs one by one (SS_SYNTH_SIMD names them: avx512, avx2, scalar). A path
// this CPU cannot run falls back to a lower one (simd.hpp), so a case for it would pass on another
// path: SS_SKIP_UNLESS_THE_CPU_RUNS skips it instead, by name, as gtest reports skips.
#pragma once

#include <string_view>

#include <gtest/gtest.h>

#include "../src/simd.hpp"
#include "fixtures.hpp"

namespace ss::synth::testing {

// The path synthesize() runs when SS_SYNTH_SIMD names `path`.
inline std::string_view path_run_for(const char* path) {
  ScopedEnv env("SS_SYNTH_SIMD", path);
  switch (detail::pick_simd()) {
    case detail::Simd::Avx512: return "avx512";
    case detail::Simd::Avx2: return "avx2";
    case detail::Simd::Scalar: break;
  }
  return "scalar";
}

}  // namespace ss::synth::testing

#define SS_SKIP_UNLESS_THE_CPU_RUNS(path)                                                           \
  do {                                                                                              \
    const std::string_view ran = ::ss::synth::testing::path_run_for(path);                          \
    if (ran != std::string_view(path)) GTEST_SKIP() << (path) << ": this CPU cannot run it (" << ran << " would run)"; \
  } while (0)
