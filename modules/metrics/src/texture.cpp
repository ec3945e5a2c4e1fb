#include "ss/metrics/texture.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/metrics/region.hpp"

namespace ss::metrics {

void TextureOptions::check() const {
  check_arg(scales >= 1 && scales <= 8, "scales", scales, "1 to 8 octaves");
  check_arg(orientation_bins >= 2 && orientation_bins <= 180, "orientation_bins", orientation_bins, "2 to 180 bins");
}

TextureStats texture_stats(const cv::Mat& rgb, const cv::Mat& region, const TextureOptions& options) {
  options.check();
  const cv::Mat luma = luminance255(rgb, "rgb");
  check_region(region, "region", rgb.size());
  const std::int64_t count = cv::countNonZero(region);
  TextureStats s;

  // Band-pass energy: differences of Gaussians an octave apart.
  std::vector<cv::Mat> blurred(options.scales + 1);
  for (int i = 0; i <= options.scales; ++i) {
    const double sigma = std::ldexp(1.0, i);
    cv::GaussianBlur(luma, blurred[i], cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT101);
  }
  for (int i = 0; i < options.scales; ++i) {
    double sum = 0;
    for (int y = 0; y < luma.rows; ++y) {
      const auto* r = region.ptr<std::uint8_t>(y);
      const float* fine = blurred[i].ptr<float>(y);
      const float* coarse = blurred[i + 1].ptr<float>(y);
      for (int x = 0; x < luma.cols; ++x) {
        if (!r[x]) continue;
        const double d = double(fine[x]) - double(coarse[x]);
        sum += d * d;
      }
    }
    s.band_energy.push_back(count ? sum / double(count) : std::numeric_limits<double>::quiet_NaN());
  }

  // Gradient orientations, unsigned, magnitude-weighted, shared linearly between neighbouring bins.
  cv::Mat gx, gy;
  cv::Sobel(luma, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REFLECT101);
  cv::Sobel(luma, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REFLECT101);
  const int nb = options.orientation_bins;
  std::vector<double> hist(nb, 0.0);
  double total = 0;
  for (int y = 0; y < luma.rows; ++y) {
    const auto* r = region.ptr<std::uint8_t>(y);
    const float* px = gx.ptr<float>(y);
    const float* py = gy.ptr<float>(y);
    for (int x = 0; x < luma.cols; ++x) {
      if (!r[x]) continue;
      const double mag = std::hypot(double(px[x]), double(py[x]));
      if (mag <= 0) continue;
      double angle = std::atan2(double(py[x]), double(px[x]));  // (-pi, pi]
      if (angle < 0) angle += std::numbers::pi;
      if (angle >= std::numbers::pi) angle -= std::numbers::pi;
      const double pos = angle / std::numbers::pi * nb - 0.5;  // bin centres at (k + 0.5) pi / nb
      const double fl = std::floor(pos);
      const double w = pos - fl;
      const int k0 = ((int(fl) % nb) + nb) % nb, k1 = (k0 + 1) % nb;
      hist[k0] += mag * (1 - w);
      hist[k1] += mag * w;
      total += mag;
    }
  }
  for (double& h : hist) h = total > 0 ? h / total : 1.0 / nb;
  s.orientation = std::move(hist);
  return s;
}

TextureDistance texture_distance(const TextureStats& a, const TextureStats& b) {
  check_arg(a.band_energy.size() == b.band_energy.size(), "b.band_energy size", b.band_energy.size(),
            "as many scales as a's");
  check_arg(a.orientation.size() == b.orientation.size(), "b.orientation size", b.orientation.size(),
            "as many bins as a's");
  TextureDistance d;
  for (std::size_t i = 0; i < a.band_energy.size(); ++i) {
    d.band_energy += std::abs(std::log((a.band_energy[i] + 1.0) / (b.band_energy[i] + 1.0)));
  }
  d.band_energy /= double(a.band_energy.size());
  for (std::size_t i = 0; i < a.orientation.size(); ++i) d.orientation += std::abs(a.orientation[i] - b.orientation[i]);
  d.orientation *= 0.5;
  return d;
}

TextureDistance texture_distance(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region,
                                 const TextureOptions& options) {
  check_arg(a.size() == b.size(), "b size", b.size(), "a's size");
  return texture_distance(texture_stats(a, region, options), texture_stats(b, region, options));
}

}  // namespace ss::metrics
