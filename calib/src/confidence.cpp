// The confidence of a calibration: how much of the rim was seen, how widely it was left implied,
// how tightly the points lie on the fit, how clearly the rim stands out, and whether a separate
// outline came close. Each gives a factor from 0 to 1; the confidence is their product.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "internal.hpp"

namespace ss::calib {

namespace {

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

}  // namespace

std::string Confidence::line() const {
  char buf[320];
  char rival_text[64];
  if (rival > 0) {
    std::snprintf(rival_text, sizeof rival_text, "a separate outline at %.0f%% of its score", 100 * rival);
  } else {
    std::snprintf(rival_text, sizeof rival_text, "no separate outline");
  }
  std::snprintf(buf, sizeof buf,
                "confidence %.2f (%s): rim seen on %.0f%% of the rays, widest unseen arc %.0f deg, rms %.2f px, "
                "rim contrast %.1f x its surroundings, %s",
                value, level.c_str(), 100 * support, largest_gap_deg, rms_px, rim_snr, rival_text);
  return buf;
}

namespace detail {

double largest_gap_deg(const std::vector<BoundaryPoint>& used, const Ellipse& e) {
  if (used.empty()) return 360;
  std::vector<double> t;
  t.reserve(used.size());
  for (const auto& p : used) t.push_back(std::atan2(p.p.y - e.cy, p.p.x - e.cx));
  std::sort(t.begin(), t.end());
  double gap = t.front() + 2 * std::numbers::pi - t.back();
  for (std::size_t i = 1; i < t.size(); ++i) gap = std::max(gap, t[i] - t[i - 1]);
  return gap * 180 / std::numbers::pi;
}

// The factors: support from 25% (nothing) to 70% of the rays (full); an unseen arc costs from
// 100 degrees and takes up to 0.8 at 220; the RMS halves it at 1.5 px; the rim's contrast counts
// from the refusal's 1.6 to 3; a rival takes it down from half the chosen one's score to the
// ambiguity's 85%.
Confidence assess_confidence(const cv::Mat& rgb8, const CalibResult& res, double rival, int rays) {
  Confidence c;
  c.support = static_cast<double>(res.used.size()) / rays;
  c.largest_gap_deg = largest_gap_deg(res.used, res.ellipse);
  c.rms_px = res.fit.rms_px;
  c.rim_snr = rim_evidence(rgb8, res.ellipse).snr;
  c.rival = rival;
  const double f_support = smoothstep(0.25, 0.7, c.support);
  const double f_gap = 1 - 0.8 * smoothstep(100, 220, c.largest_gap_deg);
  const double f_rms = 1 / (1 + std::pow(c.rms_px / 1.5, 2));
  const double f_snr = 0.3 + 0.7 * smoothstep(1.6, 3.0, c.rim_snr);
  const double f_rival = 1 - 0.8 * smoothstep(0.5, 0.85, rival);
  c.value = f_support * f_gap * f_rms * f_snr * f_rival;
  c.level = c.value >= 0.7 ? "high" : c.value >= 0.4 ? "medium" : "low";
  return c;
}

}  // namespace detail

}  // namespace ss::calib
