#include "ss/core/lit_sphere.hpp"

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
  // sample_bilinear(atlas.rgb, atlas.normal_to_pixel(n, inset)) written out (the core tests compare
  // the two, pixel by pixel). What every pixel reads is held in the band's locals: the byte stores
  // may alias anything reached through a reference, which would be reloaded at every pixel.
  for_index_bands(out.rows, threads, [&](int, int y0, int y1) {
    const double s = inset * atlas.radius, cx = atlas.center.x, cy = atlas.center.y;
    const int cols = atlas.rgb.cols, rows = atlas.rgb.rows, width = out.cols;
    const std::uint8_t* const rgb = atlas.rgb.data;
    const std::size_t step = atlas.rgb.step[0];
    for (int y = y0; y < y1; ++y) {
      const auto* m = gb.mask.ptr<std::uint8_t>(y);
      const auto* n = gb.normals.ptr<cv::Vec3f>(y);
      auto* o = out.ptr<cv::Vec3b>(y);
      for (int x = 0; x < width; ++x) {
        if (!m[x]) continue;
        const Bilinear taps(cols, rows, {cx + s * static_cast<double>(n[x][0]), cy - s * static_cast<double>(n[x][1])});
        const std::uint8_t* r0 = rgb + step * static_cast<std::size_t>(taps.row0());
        const std::uint8_t* r1 = rgb + step * static_cast<std::size_t>(taps.row1());
        for (int k = 0; k < 3; ++k) o[x][k] = Bilinear::round_to_byte(taps.mix_rows(r0, r1, 3, k));
      }
    }
  });
  return out;
}

}  // namespace ss
