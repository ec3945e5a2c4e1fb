#include "ss/core/lit_sphere.hpp"

#include <algorithm>
#include <cmath>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/round.hpp"

namespace ss {

cv::Vec3b sample_bilinear(const cv::Mat& rgb8, cv::Point2d p) {
  const double x = std::clamp(p.x, 0.0, rgb8.cols - 1.0);
  const double y = std::clamp(p.y, 0.0, rgb8.rows - 1.0);
  const int x0 = std::min(static_cast<int>(x), rgb8.cols - 2 < 0 ? 0 : rgb8.cols - 2);
  const int y0 = std::min(static_cast<int>(y), rgb8.rows - 2 < 0 ? 0 : rgb8.rows - 2);
  const int x1 = std::min(x0 + 1, rgb8.cols - 1), y1 = std::min(y0 + 1, rgb8.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const auto& a = rgb8.at<cv::Vec3b>(y0, x0);
  const auto& b = rgb8.at<cv::Vec3b>(y0, x1);
  const auto& c = rgb8.at<cv::Vec3b>(y1, x0);
  const auto& d = rgb8.at<cv::Vec3b>(y1, x1);
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) {
    const double v = (1 - fy) * ((1 - fx) * a[k] + fx * b[k]) + fy * ((1 - fx) * c[k] + fx * d[k]);
    out[k] = static_cast<std::uint8_t>(round_half_away(std::clamp(v, 0.0, 255.0)));
  }
  return out;
}

cv::Mat lit_sphere(const StyleAtlas& atlas, const GBuffer& gb, double inset, cv::Vec3b background) {
  atlas.check();
  check_image(gb.mask, "gbuffer.mask", CV_8UC1);
  check_image(gb.normals, "gbuffer.normals", CV_32FC3);
  check_arg(std::isfinite(inset) && inset > 0.0 && inset <= 1.0, "inset", inset, "a factor in (0, 1]");
  cv::Mat out(gb.mask.size(), CV_8UC3, cv::Scalar(background[0], background[1], background[2]));
  for (int y = 0; y < out.rows; ++y) {
    const auto* m = gb.mask.ptr<std::uint8_t>(y);
    const auto* n = gb.normals.ptr<cv::Vec3f>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (m[x]) o[x] = sample_bilinear(atlas.rgb, atlas.normal_to_pixel(cv::Vec3d(n[x]), inset));
    }
  }
  return out;
}

}  // namespace ss
