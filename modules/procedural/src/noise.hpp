// Screen-space noise for the procedural styles: integer-lattice hashes keyed by numbers drawn from
// ss::Rng(seed), so that a texture is an infinite, non-repeating, pure function of the pixel
// position (no table, no period, the same bytes at any thread count).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ss::procedural::detail {

inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in [0, 1) from a key and up to three lattice integers.
inline double hash_unit(std::uint64_t key, std::int64_t a, std::int64_t b, std::int64_t c = 0) {
  std::uint64_t h = mix64(key ^ (static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull));
  h = mix64(h ^ (static_cast<std::uint64_t>(b) * 0xC2B2AE3D27D4EB4Full));
  h = mix64(h ^ (static_cast<std::uint64_t>(c) * 0x165667B19E3779F9ull));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

inline double smooth01(double t) { return t * t * (3.0 - 2.0 * t); }

inline double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return smooth01(t);
}

// Value noise in [0, 1) on a unit lattice, smoothstep-interpolated.
inline double value_noise(std::uint64_t key, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = smooth01(x - fx), ty = smooth01(y - fy);
  const double a = hash_unit(key, ix, iy), b = hash_unit(key, ix + 1, iy);
  const double c = hash_unit(key, ix, iy + 1), d = hash_unit(key, ix + 1, iy + 1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// One-dimensional value noise in [0, 1).
inline double value_noise_1d(std::uint64_t key, std::int64_t row, double x) {
  const double fx = std::floor(x);
  const auto ix = static_cast<std::int64_t>(fx);
  const double t = smooth01(x - fx);
  const double a = hash_unit(key, row, ix, 7), b = hash_unit(key, row, ix + 1, 7);
  return a + (b - a) * t;
}

// Fractal sum of `octaves` value noises, the first with lattice period `period` px, each next
// half as large and half as strong; normalised to [0, 1).
inline double fbm(std::uint64_t key, double x, double y, double period, int octaves) {
  double sum = 0, norm = 0, amp = 1, p = period;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * value_noise(key + 0x51ED27u * static_cast<std::uint64_t>(i + 1), x / p, y / p);
    norm += amp;
    amp *= 0.5;
    p *= 0.5;
  }
  return sum / norm;
}

}  // namespace ss::procedural::detail
