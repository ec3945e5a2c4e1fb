// Texture statistics that do not need pixel correspondence: how much contrast lives at each scale
// (band-pass energy) and which way the strokes run (gradient-orientation histogram). Two drawings
// of the same style agree in these even when no pixel lines up.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace ss::metrics {

struct TextureOptions {
  // Band-pass octaves: band s is G(sigma_s) - G(2 sigma_s) of the luminance, sigma_s = 2^s px,
  // s = 0 .. scales-1 (1..8 px for the default). 1 to 8.
  int scales = 4;
  // Unsigned gradient orientations over [0, pi), magnitude-weighted, linearly shared between the
  // two nearest bins (circularly). 2 to 180.
  int orientation_bins = 8;

  void check() const;
};

struct TextureStats {
  std::vector<double> band_energy;  // mean squared band-pass response per scale (luminance^2, 0..255 units)
  std::vector<double> orientation;  // normalised histogram (sums to 1; uniform when there is no gradient)
};

struct TextureDistance {
  // Mean over scales of |ln((Ea + 1) / (Eb + 1))|: 0 for equal energies, ln 2 = 0.69 when every
  // scale differs by a factor of two. The +1 (luminance^2) keeps flat regions finite.
  double band_energy = 0;
  // Total variation between the histograms, 0.5 * sum |ha - hb|: 0 equal, 1 disjoint.
  double orientation = 0;
};

// Statistics over the region (pixels whose centre lies in it; filters read the whole image).
// For an empty region: NaN energies and a uniform histogram.
TextureStats texture_stats(const cv::Mat& rgb, const cv::Mat& region, const TextureOptions& options = {});

TextureDistance texture_distance(const TextureStats& a, const TextureStats& b);
TextureDistance texture_distance(const cv::Mat& a, const cv::Mat& b, const cv::Mat& region,
                                 const TextureOptions& options = {});

}  // namespace ss::metrics
