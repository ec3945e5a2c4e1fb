// The calibration against the seeded synthetic set (calib/sets): every sphere found, the centre
// and axes within the thresholds, and the Ceres refinement better than the OpenCV fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ss/calib/calibrate.hpp"
#include "synthetic.hpp"

namespace {

using ss::calib::Ellipse;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

double centre_error(const Ellipse& e, const Ellipse& t) { return std::hypot(e.cx - t.cx, e.cy - t.cy); }
double axis_error(const Ellipse& e, const Ellipse& t) {
  return std::max(std::abs(e.a - t.a) / t.a, std::abs(e.b - t.b) / t.b);
}

constexpr int kCases = 60;

TEST(SyntheticSet, FoundAccurateAndRefinementHelps) {
  std::vector<double> centre, axes, centre0, axes0, rim, rim0;
  int found = 0;
  for (int s = 0; s < kCases; ++s) {
    const auto c = ss::calib::sets::make_case(static_cast<std::uint64_t>(s));
    try {
      const auto r = ss::calib::calibrate(c.rgb);
      ++found;
      centre.push_back(centre_error(r.ellipse, c.truth));
      axes.push_back(axis_error(r.ellipse, c.truth));
      centre0.push_back(centre_error(r.initial, c.truth));
      axes0.push_back(axis_error(r.initial, c.truth));
      rim.push_back(ss::calib::max_radial_difference(c.truth, r.ellipse));
      rim0.push_back(ss::calib::max_radial_difference(c.truth, r.initial));
      EXPECT_LT(centre.back(), 0.1 * c.truth.b) << "case " << s << ": " << c.describe();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << s << " (" << c.describe() << "): " << e.what();
    }
  }
  const double c50 = quantile(centre, 0.5), c90 = quantile(centre, 0.9), a50 = quantile(axes, 0.5);
  const double i50 = quantile(centre0, 0.5), i90 = quantile(centre0, 0.9), ia50 = quantile(axes0, 0.5);
  const double r50 = quantile(rim, 0.5), ir50 = quantile(rim0, 0.5);
  std::printf("refined: centre median %.3f px, p90 %.3f px; axes median %.4f%%; rim max-distance median %.3f px\n", c50,
              c90, 100 * a50, r50);
  std::printf("initial: centre median %.3f px, p90 %.3f px; axes median %.4f%%; rim max-distance median %.3f px\n", i50,
              i90, 100 * ia50, ir50);
  EXPECT_EQ(found, kCases);
  EXPECT_LT(c50, 0.5);
  EXPECT_LT(c90, 1.5);
  EXPECT_LT(a50, 0.005);
  // The refinement must be measurably better than the OpenCV fit on the same points.
  EXPECT_LT(c90, 0.8 * i90);
  EXPECT_LT(r50, 0.9 * ir50);
}

}  // namespace
