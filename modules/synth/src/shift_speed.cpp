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
  // The maps' rows by pointer, held by value, so that the bands' loops keep them in registers.
  const std::uint8_t* const mask = gb.mask.data;
  const std::size_t mask_step = gb.mask.step[0];
  const std::uint8_t* const normals = gb.normals.data;
  const std::size_t normal_step = gb.normals.step[0];
  auto in = [=](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && mask[y * mask_step + x] != 0; };
  auto c = [=](int x, int y) {
    const float* n = reinterpret_cast<const float*>(normals + y * normal_step) + 3 * x;
    return cv::Vec2d(k * n[0], -k * n[1]);
  };
  // d c_q along (dx, dy): central where both neighbours are object pixels, one-sided, or 0.
  auto diff = [=](int x, int y, int dx, int dy) {
    const bool p = in(x + dx, y + dy), m = in(x - dx, y - dy);
    if (p && m) return 0.5 * (c(x + dx, y + dy) - c(x - dx, y - dy));
    if (p) return c(x + dx, y + dy) - c(x, y);
    if (m) return c(x, y) - c(x - dx, y - dy);
    return cv::Vec2d(0, 0);
  };
  const double speed = o.shift_speed, span = o.shift_speed_span;
  const double slow2 = speed * speed * (1.0 - 1e-9);  // below shift_speed^2, safely
  // Rows in bands on the threads, into the whole map; kept only when some pixel is faster.
  shift.assign(static_cast<std::size_t>(W) * H, static_cast<float>(t0));
  std::vector<char> faster(static_cast<std::size_t>(std::max(1, threads)), 0);
  for_row_bands(H, threads, [&](int band, int y0, int y1) {
    float* const out = shift.data();
    bool any = false;  // a local, not the char in `faster`, which may alias everything the loop reads
    for (int y = y0; y < y1; ++y) {
      const auto* m = gb.mask.ptr<std::uint8_t>(y);
      for (int x = rows[static_cast<std::size_t>(y)].first; x <= rows[static_cast<std::size_t>(y)].last; ++x) {
        if (!m[x]) continue;
        const cv::Vec2d jx = diff(x, y, 1, 0), jy = diff(x, y, 0, 1);
        // The larger singular value of [jx jy]: sqrt((F + sqrt(F^2 - 4 det^2)) / 2), F = |J|^2.
        const double f = jx.dot(jx) + jy.dot(jy), det = jx[0] * jy[1] - jy[0] * jx[1];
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
