// The evidence the refusals read besides the rim's colour step (rim_evidence, calibrate.cpp): how
// the traced arcs bend against the fitted curve, and the tone of the disc against the paper.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "internal.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

namespace detail {

// How much the traced rim bends compared with the fitted curve: over 40-degree arcs (every 20
// degrees) that have points on at least 60% of their rays, the median of (sagitta of the points'
// middle from the chord through their ends) / (the same on the fitted curve). ~1 on a drawn sphere,
// ~0 on the straight sides of a swatch; 1 when fewer than two arcs are traced.
double arc_bend(const std::vector<BoundaryPoint>& used, const Ellipse& e, int rays) {
  // Points by angle around the centre; arcs of 40 degrees every 20 degrees.
  std::vector<std::pair<double, cv::Point2d>> a;
  for (const auto& p : used) {
    double t = std::atan2(p.p.y - e.cy, p.p.x - e.cx);
    if (t < 0) t += 2 * std::numbers::pi;
    a.push_back({t, p.p});
  }
  std::sort(a.begin(), a.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  const double w = 40 * std::numbers::pi / 180;
  const int need = static_cast<int>(0.6 * rays * 40 / 360);
  std::vector<double> ratios;
  for (int k = 0; k < 18; ++k) {
    const double t0 = k * w / 2;
    std::vector<cv::Point2d> arc;
    for (const auto& [t, p] : a) {
      double d = t - t0;
      if (d < 0) d += 2 * std::numbers::pi;
      if (d < w) arc.push_back(p);
    }
    if (static_cast<int>(arc.size()) < std::max(need, 9)) continue;
    // Sagitta: the middle point's distance from the chord through the ends (each the mean of 3).
    const int n = static_cast<int>(arc.size());
    const cv::Point2d p0 = (arc[0] + arc[1] + arc[2]) / 3, p1 = (arc[n - 1] + arc[n - 2] + arc[n - 3]) / 3;
    const cv::Point2d pm = (arc[n / 2 - 1] + arc[n / 2] + arc[n / 2 + 1]) / 3;
    auto sagitta = [](cv::Point2d q0, cv::Point2d q1, cv::Point2d qm) {
      const cv::Point2d c = q1 - q0;
      const double len = cv::norm(c);
      return len > 0 ? std::abs(c.x * (qm.y - q0.y) - c.y * (qm.x - q0.x)) / len : 0.0;
    };
    // The same for the fitted curve through the points' directions.
    auto on_curve = [&](cv::Point2d q) {
      const double phi = std::atan2(q.y - e.cy, q.x - e.cx);
      return e.center() + e.radius_along(phi) * cv::Point2d(std::cos(phi), std::sin(phi));
    };
    const double expect = sagitta(on_curve(p0), on_curve(p1), on_curve(pm));
    if (expect > 0.5) ratios.push_back(sagitta(p0, p1, pm) / expect);
  }
  if (ratios.size() < 2) return 1.0;  // too few traced arcs to judge
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  return ratios[ratios.size() / 2];
}

}  // namespace detail

double region_contrast(const cv::Mat& rgb8, const Ellipse& e) {
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), s = std::sin(th);
  const double reach = 1.4 * e.a;
  const int x0 = std::max(0, static_cast<int>(e.cx - reach)), x1 = std::min(rgb8.cols - 1, static_cast<int>(e.cx + reach));
  const int y0 = std::max(0, static_cast<int>(e.cy - reach)), y1 = std::min(rgb8.rows - 1, static_cast<int>(e.cy + reach));
  const int step = std::max(1, static_cast<int>(e.a / 100));
  // The disc and the ring around in angular sectors, each side's colour the per-channel median of
  // its sectors' means. Colour, not luminance: a blue sphere on red hatching may have its tone.
  // Medians of sectors: a cast shadow along a few of the ring's sectors does not darken the paper
  // (a faint sphere's inside would then have the tone of its surroundings), nor does its lit side
  // or its shadowed foot move the inside's. A pattern over the whole sheet (ruled lines) is alike
  // in every sector, inside and out.
  constexpr int kSectors = 16;
  std::vector<cv::Vec3d> sum_out(kSectors), sum_in(kSectors);
  std::vector<long> n_out(kSectors, 0), n_in(kSectors, 0);
  for (int y = y0; y <= y1; y += step) {
    for (int x = x0; x <= x1; x += step) {
      const double dx = x - e.cx, dy = y - e.cy;
      const double u = (c * dx + s * dy) / e.a, v = (-s * dx + c * dy) / e.b;
      const double q = std::sqrt(u * u + v * v);
      if (q >= 0.9 && (q <= 1.1 || q >= 1.4)) continue;
      const cv::Vec3d px(rgb8.at<cv::Vec3b>(y, x));
      double t = std::atan2(v, u);
      if (t < 0) t += 2 * std::numbers::pi;
      const int k = std::min(kSectors - 1, static_cast<int>(t / (2 * std::numbers::pi) * kSectors));
      if (q < 0.9) {
        sum_in[k] += px;
        ++n_in[k];
      } else {
        sum_out[k] += px;
        ++n_out[k];
      }
    }
  }
  auto median_of_means = [&](const std::vector<cv::Vec3d>& sum, const std::vector<long>& n) -> std::optional<cv::Vec3d> {
    cv::Vec3d med;
    for (int ch = 0; ch < 3; ++ch) {
      std::vector<double> v;
      for (int k = 0; k < kSectors; ++k) {
        if (n[k] > 0) v.push_back(sum[k][ch] / n[k]);
      }
      if (v.empty()) return std::nullopt;
      std::sort(v.begin(), v.end());
      const std::size_t m = v.size();
      med[ch] = m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
    }
    return med;
  };
  const auto paper = median_of_means(sum_out, n_out);
  if (!paper) return 255;  // nothing to compare with: do not refuse on this ground
  std::vector<double> inside;  // RMS over the channels: a grey step's own size
  for (int k = 0; k < kSectors; ++k) {
    if (n_in[k] > 0) inside.push_back(cv::norm(sum_in[k] / static_cast<double>(n_in[k]) - *paper) / std::sqrt(3.0));
  }
  if (inside.empty()) return 255;
  std::sort(inside.begin(), inside.end());
  return inside[3 * inside.size() / 4];
}

}  // namespace ss::calib
