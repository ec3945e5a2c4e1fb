#include "ss/metrics/texture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "test_images.hpp"

namespace ss::metrics {
namespace {
using testing::full_region;
using testing::grey32f;

cv::Mat stripes(int period, bool vertical, double contrast = 0.4) {
  return grey32f(96, 96, [=](int x, int y) {
    const int t = vertical ? x : y;
    return 0.5 + contrast * std::sin(2 * std::numbers::pi * t / period);
  });
}

TEST(Texture, IdenticalImagesAreAtZeroDistance) {
  const cv::Mat a = stripes(8, true);
  const TextureDistance d = texture_distance(a, a, full_region(a.size()));
  EXPECT_EQ(d.band_energy, 0.0);
  EXPECT_EQ(d.orientation, 0.0);
}

TEST(Texture, OrientationHistogramSeesTheStrokeDirection) {
  const TextureStats v = texture_stats(stripes(8, true), full_region({96, 96}));
  const TextureStats h = texture_stats(stripes(8, false), full_region({96, 96}));
  EXPECT_NEAR(std::accumulate(v.orientation.begin(), v.orientation.end(), 0.0), 1.0, 1e-9);
  // Vertical stripes: horizontal gradients, angle 0 or pi, shared by the first and last bins.
  EXPECT_NEAR(v.orientation[0] + v.orientation[7], 1.0, 1e-6);
  // Horizontal stripes: vertical gradients, angle pi/2, shared by bins 3 and 4.
  EXPECT_NEAR(h.orientation[3] + h.orientation[4], 1.0, 1e-6);
  EXPECT_NEAR(texture_distance(v, h).orientation, 1.0, 1e-6);
  // Diagonal stripes sit half way.
  const cv::Mat diag = grey32f(96, 96, [](int x, int y) { return 0.5 + 0.4 * std::sin(2 * std::numbers::pi * (x + y) / 8.0); });
  const TextureStats d = texture_stats(diag, full_region({96, 96}));
  EXPECT_GT(d.orientation[1] + d.orientation[2] + d.orientation[5] + d.orientation[6], 0.95);
}

TEST(Texture, BandEnergyScalesWithContrastSquared) {
  const cv::Mat lo = stripes(8, true, 0.1), hi = stripes(8, true, 0.3);
  const TextureStats a = texture_stats(lo, full_region(lo.size())), b = texture_stats(hi, full_region(hi.size()));
  ASSERT_EQ(a.band_energy.size(), 4u);
  for (int s = 0; s < 4; ++s) {
    if (a.band_energy[s] < 1e-3) continue;
    EXPECT_NEAR(b.band_energy[s] / a.band_energy[s], 9.0, 1e-3) << "scale " << s;
  }
}

TEST(Texture, BandEnergyPeaksAtTheMatchingScale) {
  // Fine stripes put their energy in the fine bands, coarse stripes in the coarse ones.
  const TextureStats fine = texture_stats(stripes(4, true), full_region({96, 96}));
  const TextureStats coarse = texture_stats(stripes(32, true), full_region({96, 96}));
  EXPECT_GT(fine.band_energy[0], fine.band_energy[3]);
  EXPECT_GT(coarse.band_energy[3], coarse.band_energy[0]);
  const TextureDistance d = texture_distance(stripes(4, true), stripes(32, true), full_region({96, 96}));
  EXPECT_GT(d.band_energy, 1.0);
  EXPECT_LT(d.orientation, 0.01);
  // A flat image has no energy and a uniform histogram.
  const TextureStats flat = texture_stats(grey32f(20, 20, [](int, int) { return 0.3; }), full_region({20, 20}));
  for (double e : flat.band_energy) EXPECT_NEAR(e, 0.0, 1e-6);
  for (double h : flat.orientation) EXPECT_DOUBLE_EQ(h, 1.0 / 8);
}

TEST(Texture, RefusesBadOptions) {
  TextureOptions o;
  o.scales = 0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.orientation_bins = 1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  TextureStats a, b;
  a.band_energy = {1, 2};
  b.band_energy = {1};
  EXPECT_THROW(texture_distance(a, b), std::invalid_argument);
}

}  // namespace
}  // namespace ss::metrics
