#include "ss/metrics/tone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/metrics/region.hpp"

namespace ss::metrics {

void ToneOptions::check() const {
  check_arg(std::isfinite(sigma) && sigma > 0 && sigma <= 64, "sigma", sigma, "a blur sigma in (0, 64] px");
}

cv::Mat region_blur(const cv::Mat& luma, const cv::Mat& region, double sigma) {
  cv::Mat m;
  region.convertTo(m, CV_32FC1, 1.0 / 255.0);
  cv::threshold(m, m, 0, 1, cv::THRESH_BINARY);
  cv::Mat num = luma.mul(m), den;
  // Zero beyond the image in both, so the ratio is a weighted mean of region pixels only.
  cv::GaussianBlur(num, num, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT);
  cv::GaussianBlur(m, den, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT);
  cv::Mat out(luma.size(), CV_32FC1, cv::Scalar(0));
  for (int y = 0; y < out.rows; ++y) {
    const auto* r = region.ptr<std::uint8_t>(y);
    const float* n = num.ptr<float>(y);
    const float* d = den.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (r[x] && d[x] > 0) o[x] = n[x] / d[x];
    }
  }
  return out;
}

namespace {

// The mean over the region of f(B(y_a), B(y_b)), NaN for an empty region.
template <class F>
double mean_blurred(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region, const ToneOptions& options, F f) {
  options.check();
  const cv::Mat ya = luminance255(a, "a"), yb = luminance255(b, "b");
  check_arg(a.size() == b.size(), "b size", b.size(), "a's size");
  check_region(region, "region", a.size());
  const cv::Mat ba = region_blur(ya, region, options.sigma), bb = region_blur(yb, region, options.sigma);
  double sum = 0;
  std::int64_t n = 0;
  for (int y = 0; y < region.rows; ++y) {
    const auto* r = region.ptr<std::uint8_t>(y);
    const float* pa = ba.ptr<float>(y);
    const float* pb = bb.ptr<float>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (!r[x]) continue;
      sum += f(double(pa[x]), double(pb[x]));
      ++n;
    }
  }
  return n ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double tone_error(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region, const ToneOptions& options) {
  return mean_blurred(a, b, region, options, [](double pa, double pb) { return std::abs(pa - pb); });
}

double darkening(const cv::Mat& out, const cv::Mat& reference, const cv::Mat& region, const ToneOptions& options) {
  return mean_blurred(out, reference, region, options, [](double po, double pr) { return std::max(0.0, pr - po); });
}

}  // namespace ss::metrics
