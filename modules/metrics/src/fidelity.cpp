#include "ss/metrics/fidelity.hpp"

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/metrics/region.hpp"

namespace ss::metrics {

namespace {
cv::Mat rgb255(const cv::Mat& rgb, const char* name) {
  if (rgb.type() != CV_8UC3 && rgb.type() != CV_32FC3) {
    fail_arg(name, rgb.empty() ? "an empty image" : "an image of another type", "CV_8UC3 RGB or CV_32FC3 RGB in [0, 1]");
  }
  cv::Mat f;
  rgb.convertTo(f, CV_32FC3, rgb.depth() == CV_8U ? 1.0 : 255.0);
  return f;
}
}  // namespace

double psnr(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region) {
  const cv::Mat fa = rgb255(a, "a"), fb = rgb255(b, "b");
  check_arg(a.size() == b.size(), "b size", b.size(), "a's size");
  check_region(region, "region", a.size());
  double sse = 0;
  std::int64_t n = 0;
  for (int y = 0; y < region.rows; ++y) {
    const auto* r = region.ptr<std::uint8_t>(y);
    const auto* pa = fa.ptr<cv::Vec3f>(y);
    const auto* pb = fb.ptr<cv::Vec3f>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (!r[x]) continue;
      for (int c = 0; c < 3; ++c) {
        const double e = double(pa[x][c]) - double(pb[x][c]);
        sse += e * e;
      }
      ++n;
    }
  }
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mse = sse / double(3 * n);
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

void SsimOptions::check() const {
  check_arg(std::isfinite(sigma) && sigma > 0 && sigma <= 16, "sigma", sigma, "a window sigma in (0, 16] px");
  check_arg(std::isfinite(k1) && k1 > 0, "k1", k1, "a positive stabiliser");
  check_arg(std::isfinite(k2) && k2 > 0, "k2", k2, "a positive stabiliser");
}

cv::Mat ssim_map(const cv::Mat& a, const cv::Mat& b, const SsimOptions& options) {
  options.check();
  const cv::Mat x = luminance255(a, "a"), y = luminance255(b, "b");
  check_arg(a.size() == b.size(), "b size", b.size(), "a's size");
  // Window radius 3.5 sigma (11 px for sigma 1.5, as in Wang et al.).
  const int half = std::max(1, int(std::round(3.5 * options.sigma)));
  const int k = 2 * half + 1;
  const cv::Size win(k, k);
  auto blur = [&](const cv::Mat& m) {
    cv::Mat o;
    cv::GaussianBlur(m, o, win, options.sigma, options.sigma, cv::BORDER_REFLECT101);
    return o;
  };
  const cv::Mat mx = blur(x), my = blur(y);
  const cv::Mat sxx = blur(x.mul(x)) - mx.mul(mx);
  const cv::Mat syy = blur(y.mul(y)) - my.mul(my);
  const cv::Mat sxy = blur(x.mul(y)) - mx.mul(my);
  const double c1 = std::pow(options.k1 * 255.0, 2), c2 = std::pow(options.k2 * 255.0, 2);
  cv::Mat out(x.size(), CV_32FC1);
  for (int r = 0; r < out.rows; ++r) {
    const float *pmx = mx.ptr<float>(r), *pmy = my.ptr<float>(r);
    const float *pxx = sxx.ptr<float>(r), *pyy = syy.ptr<float>(r), *pxy = sxy.ptr<float>(r);
    float* o = out.ptr<float>(r);
    for (int c = 0; c < out.cols; ++c) {
      const double num = (2.0 * pmx[c] * pmy[c] + c1) * (2.0 * pxy[c] + c2);
      const double den = (double(pmx[c]) * pmx[c] + double(pmy[c]) * pmy[c] + c1) * (double(pxx[c]) + pyy[c] + c2);
      o[c] = float(num / den);
    }
  }
  return out;
}

double ssim(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region, const SsimOptions& options) {
  const cv::Mat map = ssim_map(a, b, options);
  check_region(region, "region", a.size());
  const std::int64_t n = cv::countNonZero(region);
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (int y = 0; y < region.rows; ++y) {
    const auto* r = region.ptr<std::uint8_t>(y);
    const float* m = map.ptr<float>(y);
    for (int x = 0; x < region.cols; ++x) if (r[x]) sum += m[x];
  }
  return sum / double(n);
}

}  // namespace ss::metrics
