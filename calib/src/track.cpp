// Tracing one candidate sphere on the coarse image: a wide pass whose consensus circle drops
// shadow edges, table edges and clutter, then a narrow pass that scores the candidate.
#include <algorithm>
#include <cmath>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

// An ellipse fit that falls back to a circle when the arc is too short for an ellipse to be sane.
Ellipse tracking_fit(const std::vector<cv::Point2d>& pts, bool circle, const Ellipse& prev) {
  const Ellipse c = fit_circle_lsq(pts);
  if (circle || pts.size() < 12) return c;
  const Ellipse e = fit_ellipse_ams(pts);
  const double r = prev.mean_radius();
  if (!(e.b > 0.6 * e.a) || !std::isfinite(e.cx) || cv::norm(e.center() - prev.center()) > 0.3 * r ||
      std::abs(e.mean_radius() - r) > 0.3 * r) {
    return c;
  }
  return e;
}

}  // namespace

std::optional<Tracked> track(const cv::Mat& rgb8, const Candidate& cand, const CalibOptions& opt) {
  Tracked t;
  t.w = make_work_image(rgb8, cand.center, cand.radius, coarse_factor(cand.radius));
  const Ellipse start = t.w.to_work(Ellipse::circle(cand.center.x, cand.center.y, cand.radius));
  const bool circle = opt.shape == Shape::Circle;
  const double r = start.a;
  // Pass 1: a wide window (no wider than a hint's tolerance); a consensus circle drops shadow
  // edges, table edges and clutter.
  double window = 0.2 * r;
  if (opt.hint && opt.hint->tolerance > 0) window = std::min(window, opt.hint->tolerance / t.w.factor + 2);
  auto pts = points_of(gather_edges(t.w.coarse, start, opt.rays, window));
  const auto in = ransac_circle(pts, std::max(2.0, 0.05 * r), 400);
  if (in.size() < 12) return std::nullopt;
  std::vector<cv::Point2d> sub;
  std::vector<char> keep(pts.size(), 0);
  for (int i : in) {
    sub.push_back(pts[i]);
    keep[i] = 1;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) t.dropped.push_back(t.w.to_scan(pts[i]));
  }
  Ellipse e = tracking_fit(sub, circle, start);
  for (double thr : {0.03 * r + 1.5, 0.015 * r + 1.5}) {
    const auto s = points_near(pts, e, thr);
    if (s.size() < 12) return std::nullopt;
    e = tracking_fit(s, circle, e);
  }
  // Pass 2: around the tracked curve, still on the coarse image; it scores the candidate.
  const auto edges = gather_edges(t.w.coarse, e, opt.rays, 0.05 * r + 3);
  const auto s = points_near(points_of(edges), e, 0.015 * r + 1.5);
  if (s.size() < 12) return std::nullopt;
  e = tracking_fit(s, circle, e);
  int support = 0;
  double strength = 0;
  for (const auto& ed : edges) {
    if (e.distance(ed.p) < 0.015 * r + 1.5) {
      ++support;
      strength += ed.strength;
      t.traced.push_back(t.w.to_scan(ed.p));
    }
  }
  // Mean contrast per ray, times sqrt(radius): a highlight or a shading band inside the sphere can
  // be as crisp as the rim, but the rim is the larger circle.
  t.score = strength / opt.rays * std::sqrt(std::max(1.0, t.w.to_scan(e).mean_radius()));
  t.e = e;
  t.r0 = cand.radius;
  t.support = static_cast<double>(support) / opt.rays;
  return t;
}

}  // namespace ss::calib::detail
