// std::lround without the library call, for per-pixel loops (lit_sphere, both searches).
#pragma once

#include <cmath>

namespace ss {

// Rounds half away from zero, exactly as std::lround: below 1e15 in magnitude the fraction
// v - trunc(v) is exact and the rounding is inline (the libm call was a tenth of lit_sphere's
// instructions); larger, infinite or NaN values go to std::lround.
inline long round_half_away(double v) {
  if (!(std::fabs(v) < 1e15)) return std::lround(v);
  const long i = static_cast<long>(v);  // toward zero
  const double f = v - static_cast<double>(i);
  return i + static_cast<long>(f >= 0.5) - static_cast<long>(f <= -0.5);  // no branch on the fraction
}

}  // namespace ss
