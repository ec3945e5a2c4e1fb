// Synthetic inputs for the analogy tests and benchmark: a drawn sphere and a target G-buffer.
#pragma once

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/rng.hpp"

namespace ss::analogy::testing {

// A "drawn" sphere of radius r: Lambert shading from the upper left, diagonal hatching whose
// density follows the shade, paper grain, and a dark outline 2 px wide at the rim; white paper.
inline StyleAtlas drawn_sphere(int r, int margin, std::uint64_t seed) {
  const int size = 2 * (r + margin) + 1;
  const double c = r + margin;
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  Rng rng(seed);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double u = (x - c) / r, v = -(y - c) / r, rr = u * u + v * v;
      const double grain = 12 * (rng.uniform() - 0.5);
      double lum = 250 + grain;
      if (rr < 1) {
        const double nz = std::sqrt(1 - rr);
        const double shade = std::clamp(0.2 + 0.8 * (-0.5 * u + 0.5 * v + 0.7 * nz), 0.0, 1.0);
        const bool hatch = std::fmod(x + y + 1000.0, 4.0) < 4.0 * (1.0 - shade);
        lum = (hatch ? 60 : 235) + grain;
      }
      const double d = std::sqrt(rr) * r;
      if (d > r - 2.0 && d < r + 0.5) lum = 30 + grain;
      const auto b = static_cast<std::uint8_t>(std::clamp(lum, 0.0, 255.0));
      img.at<cv::Vec3b>(y, x) = {b, static_cast<std::uint8_t>(std::clamp(lum * 0.96, 0.0, 255.0)),
                                 static_cast<std::uint8_t>(std::clamp(lum * 0.9, 0.0, 255.0))};
    }
  }
  return StyleAtlas::from_image(img, c, c, r, margin, cv::Vec3b(250, 240, 225));  // the paper
}

// An ellipsoid (semi-axes ax, ay and depth az, in px) centred in a w x h image.
inline GBuffer ellipsoid(int w, int h, double ax, double ay, double az, int band = kDefaultBand) {
  cv::Mat n(h, w, CV_32FC3, cv::Scalar(0, 0, 0)), m(h, w, CV_8UC1, cv::Scalar(0));
  const double cx = (w - 1) / 2.0, cy = (h - 1) / 2.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double u = (x - cx) / ax, v = -(y - cy) / ay, rr = u * u + v * v;
      if (rr >= 1) continue;
      const double z = std::sqrt(1 - rr);
      cv::Vec3d g(u / ax, v / ay, z / az);  // gradient of the implicit surface
      g /= cv::norm(g);
      n.at<cv::Vec3f>(y, x) = cv::Vec3f(g);
      m.at<std::uint8_t>(y, x) = 255;
    }
  }
  return gbuffer_from_normals(n, m, band);
}

// Smooth random texture in [0, 1]: blobs of several sizes plus fine noise.
inline cv::Mat texture(int w, int h, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat t(h, w, CV_32FC1, cv::Scalar(0.5));
  for (int i = 0; i < 40; ++i) {
    const double x0 = rng.uniform(0, w), y0 = rng.uniform(0, h), s = rng.uniform(1.5, 6.0);
    const double a = rng.uniform(-0.4, 0.4);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        t.at<float>(y, x) += static_cast<float>(a * std::exp(-((x - x0) * (x - x0) + (y - y0) * (y - y0)) / (2 * s * s)));
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) t.at<float>(y, x) += static_cast<float>(0.15 * (rng.uniform() - 0.5));
  cv::min(cv::max(t, 0.0), 1.0, t);
  return t;
}

inline cv::Mat gray_to_rgb8(const cv::Mat& g) {
  cv::Mat g8, rgb;
  g.convertTo(g8, CV_8UC1, 255.0);
  cv::cvtColor(g8, rgb, cv::COLOR_GRAY2RGB);
  return rgb;
}

}  // namespace ss::analogy::testing
