// The window centre's rounding and clamp (sweep_setup.hpp's clamp_centre: inside the clamp's range
// the truncation plus one where the fraction is at least 0.5) against its definition: std::lround
// of each coordinate, clamped so that the window lies inside the atlas.
#include "../src/sweep_setup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ss/core/rng.hpp"

namespace ss::synth {
namespace {

cv::Point definition(cv::Point2d p, int half, cv::Size atlas) {
  auto one = [&](double v, int side) {
    return static_cast<int>(std::clamp<long>(std::lround(v), half, side - 1 - half));
  };
  return {one(p.x, atlas.width), one(p.y, atlas.height)};
}

TEST(WindowCentre, ClampCentreIsTheRoundedClampedPoint) {
  Rng rng(7);
  int wrong = 0, checked = 0;
  for (const cv::Size atlas : {cv::Size(256, 256), cv::Size(31, 17), cv::Size(5, 9), cv::Size(1, 1)}) {
    for (int half = 0; 2 * half + 1 <= std::min(atlas.width, atlas.height); ++half) {
      // Quarters over the atlas and beyond (ties, both bounds), the values either side of each tie,
      // and random points.
      std::vector<double> xs, ys;
      for (double v = -3; v <= atlas.width + 3; v += 0.25) {
        xs.insert(xs.end(), {v, std::nextafter(v, -1e9), std::nextafter(v, 1e9)});
      }
      for (double v = -3; v <= atlas.height + 3; v += 0.25) {
        ys.insert(ys.end(), {v, std::nextafter(v, -1e9), std::nextafter(v, 1e9)});
      }
      for (int i = 0; i < 2000; ++i) {
        xs.push_back(rng.uniform(-4, atlas.width + 4));
        ys.push_back(rng.uniform(-4, atlas.height + 4));
      }
      for (std::size_t i = 0; i < xs.size(); ++i) {
        for (const double y : {ys[i % ys.size()], ys[(7 * i + 3) % ys.size()]}) {
          const cv::Point2d p(xs[i], y);
          wrong += detail::clamp_centre(p, half, atlas) != definition(p, half, atlas);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 50000);
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace ss::synth
