#include "shift_speed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ss/core/row_bands.hpp"

namespace ss::synth::detail {

std::vector<float> shift_fractions(const GBuffer& gb, const Options& o, double normal_scale,
                                   const std::vector<RowSpan>& rows, int threads) {
  std::vector<float> shift;
  const double t0 = o.tone_shift;
  if (o.shift_speed <= 0) return shift;
  const int W = gb.mask.cols, H = gb.mask.rows;
  const double k = normal_scale;
  const std::uint8_t* const mask = gb.mask.data;
  const std::size_t mask_step = gb.mask.step[0];
  const std::uint8_t* const normals = gb.normals.data;
  const std::size_t normal_step = gb.normals.step[0];
  // d c_q along one axis from the normals at q + d (`plus`), q and q - d (`minus`), c = k (n_x, -n_y):
  // central where both neighbours are object pixels, one-sided, or 0; in double, as Vec2d would.
  const auto diff = [k](bool p, bool m, const float* plus, const float* here, const float* minus, double& d0,
                        double& d1) {
    if (p && m) {
      d0 = 0.5 * (k * plus[0] - k * minus[0]);
      d1 = 0.5 * (-k * plus[1] - -k * minus[1]);
    } else if (p) {
      d0 = k * plus[0] - k * here[0];
      d1 = -k * plus[1] - -k * here[1];
    } else if (m) {
      d0 = k * here[0] - k * minus[0];
      d1 = -k * here[1] - -k * minus[1];
    } else {
      d0 = d1 = 0;
    }
  };
  const double speed = o.shift_speed, span = o.shift_speed_span;
  const double slow2 = speed * speed * (1.0 - 1e-9);  // below shift_speed^2, safely
  // Rows in bands on the threads, into the whole map; kept only when some pixel is faster.
  shift.assign(static_cast<std::size_t>(W) * H, static_cast<float>(t0));
  std::vector<char> faster(static_cast<std::size_t>(std::max(1, threads)), 0);
  for_index_bands(H, threads, [&](int band, int y0, int y1) {
    float* const out = shift.data();
    bool any = false;  // a local, not the char in `faster`, which may alias everything the loop reads
    for (int y = y0; y < y1; ++y) {
      // The rows above and below (null beyond the image), read by pointer: the maps' rows by value
      // so that the loop keeps them in registers.
      const std::uint8_t* const m = mask + y * mask_step;
      const std::uint8_t* const m_up = y > 0 ? m - mask_step : nullptr;
      const std::uint8_t* const m_down = y + 1 < H ? m + mask_step : nullptr;
      const float* const n = reinterpret_cast<const float*>(normals + y * normal_step);
      const float* const n_up = reinterpret_cast<const float*>(normals + (y > 0 ? y - 1 : y) * normal_step);
      const float* const n_down = reinterpret_cast<const float*>(normals + (y + 1 < H ? y + 1 : y) * normal_step);
      for (int x = rows[static_cast<std::size_t>(y)].first; x <= rows[static_cast<std::size_t>(y)].last; ++x) {
        if (!m[x]) continue;
        const std::size_t i = 3 * static_cast<std::size_t>(x);
        double jx0, jx1, jy0, jy1;
        const bool right = x + 1 < W && m[x + 1], left = x > 0 && m[x - 1];
        diff(right, left, right ? n + i + 3 : n + i, n + i, left ? n + i - 3 : n + i, jx0, jx1);
        diff(m_down && m_down[x], m_up && m_up[x], n_down + i, n + i, n_up + i, jy0, jy1);
        // The larger singular value of [jx jy]: sqrt((F + sqrt(F^2 - 4 det^2)) / 2), F = |J|^2.
        const double f = (jx0 * jx0 + jx1 * jx1) + (jy0 * jy0 + jy1 * jy1), det = jx0 * jy1 - jy0 * jx1;
        if (f < slow2) continue;  // v^2 <= F < shift_speed^2: r = 0 (the square roots skipped)
        const double v = std::sqrt(0.5 * (f + std::sqrt(std::max(0.0, f * f - 4.0 * det * det))));
        const double r = std::clamp((v - speed) / span, 0.0, 1.0);
        if (r > 0) {
          any = true;
          out[static_cast<std::size_t>(y) * W + x] = static_cast<float>(t0 + (1.0 - t0) * r);
        }
      }
    }
    faster[static_cast<std::size_t>(band)] = any;
  });
  if (std::find(faster.begin(), faster.end(), 1) == faster.end()) shift.clear();
  return shift;
}

}  // namespace ss::synth::detail
