// Fitting the outline for a shape: the OpenCV initial fit (a least-squares circle, AMS ellipse),
// the Ceres refinement, auto's choice between them; and the fit's result in scan px.
#include <cmath>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

double sum_sq_within(const std::vector<cv::Point2d>& pts, const Ellipse& e, double cap) {
  double s = 0;
  for (const auto& p : pts) s += std::pow(std::min(e.distance(p), cap), 2);
  return s;
}

// An ellipse only when it clearly explains the points better than a circle: a visible
// elongation, an RMS on the ellipse's inliers clearly below the circle's there (kEllipseMaxRmsRatio:
// the drawings' wobbly round rims gain 2-5%, the truly elliptical ones 25% and more), and a BIC gain
// for its two extra parameters on those inliers.
constexpr double kEllipseMaxRmsRatio = 0.9;
bool ellipse_needed(const std::vector<cv::Point2d>& pts, const Ellipse& circle, const Ellipse& ellipse, double cap) {
  if (1.0 - ellipse.b / ellipse.a < 0.002) return false;
  const auto in = points_near(pts, ellipse, cap);
  const double n = static_cast<double>(in.size());
  if (n < 12) return false;
  const double rss_c = sum_sq_within(in, circle, cap) + 1e-12, rss_e = sum_sq_within(in, ellipse, cap) + 1e-12;
  if (rss_e > kEllipseMaxRmsRatio * kEllipseMaxRmsRatio * rss_c) return false;
  return n * std::log(rss_c / rss_e) > 2 * 2 * std::log(n);
}

// An ellipse on which under this fraction of the traced points lie is not trusted with its two
// extra parameters (hatching around the sphere bends it: StyLit's coloured pencil, 32%; the drawn
// ellipses have 51% and more); `auto` then tracks and fits the rim as a circle from the start.
constexpr double kEllipseMinInlierFrac = 0.4;
bool ellipse_poorly_supported(const std::vector<cv::Point2d>& pts, const Ellipse& ellipse, double cap) {
  return static_cast<double>(points_near(pts, ellipse, cap).size()) < kEllipseMinInlierFrac * static_cast<double>(pts.size());
}

Refined refine(const std::vector<cv::Point2d>& pts, const Ellipse& init, bool circle, const CalibOptions& opt) {
  return refine_ceres(pts, init, circle, opt.loss == Loss::Cauchy, opt.loss_px, opt.max_iterations);
}

}  // namespace

std::optional<Outline> fit_outline(const std::vector<cv::Point2d>& pts, const CalibOptions& opt) {
  const double inl = opt.inlier_px;  // work px (scan px unless the sphere's radius exceeds 640 px)
  const bool any = opt.shape == Shape::Auto;
  Outline out;
  // Each model's initial fit and (with refine) its refinement; auto fits both.
  Ellipse circle_initial, circle_fit, ellipse_initial, ellipse_fit;
  Refined rc, re;
  if (opt.shape != Shape::Ellipse) {
    circle_initial = circle_fit = fit_circle_lsq(pts);
    if (opt.refine) circle_fit = (rc = refine(pts, circle_initial, true, opt)).e;
  }
  if (opt.shape != Shape::Circle) {
    ellipse_initial = ellipse_fit = fit_ellipse_ams(pts);
    if (opt.refine) ellipse_fit = (re = refine(pts, ellipse_initial, false, opt)).e;
  }
  if (any && ellipse_poorly_supported(pts, ellipse_fit, inl)) return std::nullopt;
  const bool circle = opt.shape == Shape::Circle || (any && !ellipse_needed(pts, circle_fit, ellipse_fit, inl));
  out.initial = circle ? circle_initial : ellipse_initial;
  out.fit = circle ? circle_fit : ellipse_fit;
  out.report.shape = circle ? "circle" : "ellipse";
  if (opt.refine) {
    const Refined& r = circle ? rc : re;
    out.report.refined = true;
    out.report.iterations = r.iterations;
    out.report.initial_cost = r.initial_cost;
    out.report.final_cost = r.final_cost;
    out.report.solver_report = r.report;
  }
  return out;
}

CalibResult outline_result(const Tracked& best, const Outline& outline, const CalibOptions& opt) {
  const WorkImage& w = best.w;
  const double inl = opt.inlier_px;
  CalibResult res;
  res.fit = outline.report;
  double ss_fin = 0, ss_init = 0;
  int n_init = 0;
  for (const auto& ed : best.edges) {
    const double d = outline.fit.distance(ed.p), di = outline.initial.distance(ed.p);
    const BoundaryPoint bp{w.to_scan(ed.p), ed.strength, ed.outline};
    if (d < inl) {
      ss_fin += d * d;
      res.used.push_back(bp);
    } else {
      res.rejected.push_back(bp);
    }
    if (di < inl) {
      ss_init += di * di;
      ++n_init;
    }
  }
  for (const auto& p : best.dropped) res.rejected.push_back({p, 0, false});
  FitReport& rep = res.fit;
  rep.points = static_cast<int>(best.edges.size());
  rep.inliers = static_cast<int>(res.used.size());
  rep.rms_px = rep.inliers > 0 ? w.factor * std::sqrt(ss_fin / rep.inliers) : 0;
  rep.initial_rms_px = n_init > 0 ? w.factor * std::sqrt(ss_init / n_init) : 0;
  res.support = static_cast<double>(rep.inliers) / opt.rays;
  res.ellipse = w.to_scan(outline.fit).normalised();
  res.initial = w.to_scan(outline.initial).normalised();
  return res;
}

}  // namespace ss::calib::detail
