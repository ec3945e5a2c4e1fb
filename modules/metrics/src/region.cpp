#include "ss/metrics/region.hpp"

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"

namespace ss::metrics {

cv::Mat object_region(const GBuffer& gb) {
  check_image(gb.mask, "gbuffer.mask", CV_8UC1);
  cv::Mat r;
  cv::compare(gb.mask, 0, r, cv::CMP_NE);
  return r;
}

cv::Mat band_region(const GBuffer& gb) {
  check_image(gb.mask, "gbuffer.mask", CV_8UC1);
  if (gb.nearest.empty()) {
    fail_arg("gbuffer.nearest", "empty", "the silhouette band (ss::compute_silhouette_band)");
  }
  check_image(gb.nearest, "gbuffer.nearest", CV_32SC2);
  check_arg(gb.nearest.size() == gb.mask.size(), "gbuffer.nearest size", gb.nearest.size(), "the mask's size");
  cv::Mat r(gb.mask.size(), CV_8UC1);
  for (int y = 0; y < r.rows; ++y) {
    const auto* n = gb.nearest.ptr<cv::Vec2i>(y);
    auto* o = r.ptr<std::uint8_t>(y);
    for (int x = 0; x < r.cols; ++x) o[x] = n[x][0] >= 0 ? 255 : 0;
  }
  return r;
}

GBuffer gbuffer_from_mask(const cv::Mat& mask, int band) {
  check_image(mask, "mask", CV_8UC1);
  GBuffer gb;
  cv::compare(mask, 0, gb.mask, cv::CMP_NE);
  gb.normals = cv::Mat(mask.size(), CV_32FC3, cv::Scalar(0, 0, 0));
  compute_silhouette_band(gb, band);
  return gb;
}

void check_region(const cv::Mat& region, const char* name, cv::Size size) {
  check_image(region, name, CV_8UC1);
  if (region.size() != size) {
    fail_arg(std::string(name) + " size", to_display(region.size()), "the image's size " + to_display(size));
  }
}

cv::Mat luminance255(const cv::Mat& rgb, const char* name) {
  if (rgb.type() != CV_8UC3 && rgb.type() != CV_32FC3) {
    fail_arg(name, rgb.empty() ? "an empty image" : "an image of another type", "CV_8UC3 RGB or CV_32FC3 RGB in [0, 1]");
  }
  cv::Mat y = luminance(rgb);
  if (rgb.depth() == CV_32F) y *= 255.0;
  return y;
}

}  // namespace ss::metrics
