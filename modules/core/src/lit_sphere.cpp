#include "ss/core/lit_sphere.hpp"

#include <cmath>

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
  for_row_bands(out.rows, threads, [&](int, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const auto* m = gb.mask.ptr<std::uint8_t>(y);
      const auto* n = gb.normals.ptr<cv::Vec3f>(y);
      auto* o = out.ptr<cv::Vec3b>(y);
      for (int x = 0; x < out.cols; ++x) {
        if (m[x]) o[x] = sample_bilinear(atlas.rgb, atlas.normal_to_pixel(cv::Vec3d(n[x]), inset));
      }
    }
  });
  return out;
}

}  // namespace ss
