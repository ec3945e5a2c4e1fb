#include "ss/core/lit_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ss/core/bilinear.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/row_bands.hpp"

namespace ss {

cv::Mat lit_sphere(const StyleAtlas& atlas, const GBuffer& gb, double inset, cv::Vec3b background, int threads) {
  atlas.check();
  check_image(gb.mask, "gbuffer.mask", CV_8UC1);
  check_image(gb.normals, "gbuffer.normals", CV_32FC3);
  check_arg(std::isfinite(inset) && inset > 0.0 && inset <= 1.0, "inset", inset, "a factor in (0, 1]");
  cv::Mat out(gb.mask.size(), CV_8UC3, cv::Scalar(background[0], background[1], background[2]));
  // sample_bilinear(atlas.rgb, atlas.normal_to_pixel(n, inset)) with its arithmetic written out
  // (the same operations in the same order, so the same bytes; the core tests compare the two),
  // the atlas's rows and limits read once: a quarter of the instructions.
  const double s = inset * atlas.radius, cx = atlas.center.x, cy = atlas.center.y;
  const int cols = atlas.rgb.cols, rows = atlas.rgb.rows;
  const double x_max = cols - 1.0, y_max = rows - 1.0;
  const int x0_max = cols - 2 < 0 ? 0 : cols - 2, y0_max = rows - 2 < 0 ? 0 : rows - 2;
  const int x1_max = cols - 1, y1_max = rows - 1;
  const std::uint8_t* const rgb = atlas.rgb.data;
  const std::size_t step = atlas.rgb.step[0];
  for_row_bands(out.rows, threads, [&](int, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const auto* m = gb.mask.ptr<std::uint8_t>(y);
      const auto* n = gb.normals.ptr<cv::Vec3f>(y);
      auto* o = out.ptr<cv::Vec3b>(y);
      for (int x = 0; x < out.cols; ++x) {
        if (!m[x]) continue;
        const double px = std::clamp(cx + s * static_cast<double>(n[x][0]), 0.0, x_max);
        const double py = std::clamp(cy - s * static_cast<double>(n[x][1]), 0.0, y_max);
        const int ax0 = std::min(static_cast<int>(px), x0_max), ay0 = std::min(static_cast<int>(py), y0_max);
        const int ax1 = std::min(ax0 + 1, x1_max), ay1 = std::min(ay0 + 1, y1_max);
        const double fx = px - ax0, fy = py - ay0, gx = 1 - fx, gy = 1 - fy;
        const std::uint8_t* r0 = rgb + step * static_cast<std::size_t>(ay0);
        const std::uint8_t* r1 = rgb + step * static_cast<std::size_t>(ay1);
        const std::uint8_t *a = r0 + 3 * ax0, *b = r0 + 3 * ax1, *c = r1 + 3 * ax0, *d = r1 + 3 * ax1;
        for (int k = 0; k < 3; ++k) {
          const double v = std::clamp(gy * (gx * a[k] + fx * b[k]) + fy * (gx * c[k] + fx * d[k]), 0.0, 255.0);
          const int i = static_cast<int>(v);  // round_half_away on [0, 255]
          o[x][k] = static_cast<std::uint8_t>(i + (v - i >= 0.5));
        }
      }
    }
  });
  return out;
}

}  // namespace ss
