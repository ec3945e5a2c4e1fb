// Which reading of the rim the fit takes: its edges (the strongest colour edge along each ray, a
// drawn line's middle) or, for a sphere drawn in marks without an outline, where its marks fall to
// the paper (implied.cpp). The outline's own edge stays preferred: the marks' reading is taken only
// when the drawing has no outline, and when it differs from the edges' one and explains the marks'
// fall to the paper better. What was examined goes into the diagnosis, which a refusal carries out.
#include <algorithm>
#include <optional>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

// The drawing has an outline, whose own edge is the rim, when a drawn line's middle lies on the
// fitted curve on most of the rays (kOutlinedRays). Counting the line middles among all the
// points is not enough: hatching or pencil strokes crossing the rays are dark valleys too, found
// on every ray, but they lie on no one curve (their share of the rays on the fit was 53% at most
// on the hard kinds, the outlined spheres' 66% and more).
constexpr double kOutlinedRays = 0.6;
bool outlined(const std::vector<RayEdge>& edges, const Ellipse& fit, const CalibOptions& opt) {
  const auto n = std::count_if(edges.begin(), edges.end(),
                               [&](const RayEdge& e) { return e.outline && fit.distance(e.p) < opt.inlier_px; });
  return static_cast<double>(n) > kOutlinedRays * opt.rays;
}

// The outline of points for opt.shape; for auto, a circle when the ellipse is too poorly supported.
std::optional<Outline> fit_or_circle(const std::vector<cv::Point2d>& pts, const CalibOptions& opt) {
  if (auto o = fit_outline(pts, opt)) return o;
  CalibOptions as_circle = opt;
  as_circle.shape = Shape::Circle;
  return fit_outline(pts, as_circle);
}

// Two readings of one rim that agree to within a pixel and a half (or 1% of the radius): the same
// rim, and the edges' reading, sharper, stands.
bool same_rim(const Ellipse& a, const Ellipse& b) {
  const double tol = std::max(1.5, 0.01 * a.mean_radius());
  return cv::norm(a.center() - b.center()) < tol && std::abs(a.mean_radius() - b.mean_radius()) < tol;
}

}  // namespace

namespace {

// The rim of ranked[0], by its edges or its marks; `outline_refused` set when the fitted outline
// was refused as no sphere's rim (refuse_unless_sphere).
CalibResult read_best(const cv::Mat& rgb8, const CalibOptions& opt, CalibDiagnosis& diag, const std::vector<Tracked>& ranked,
                      bool& outline_refused) {
  std::optional<Outline> by_edges;
  if (!ranked.empty()) {
    by_edges = fit_outline(points_of(ranked[0].edges), opt);
    if (!by_edges) {  // auto, and an ellipse too poorly supported to trust: trace and fit a circle from the start
      CalibOptions as_circle = opt;
      as_circle.shape = Shape::Circle;
      diag = {};
      return read_rim(rgb8, as_circle, diag);
    }
  }
  std::optional<ImpliedReading> implied;
  std::optional<Outline> by_marks;
  if (ranked.empty() || !outlined(ranked[0].edges, by_edges->fit, opt)) {
    // The marks read from the object's best-ranked readings and its largest one (each costs a work
    // image and its marks): the marks lie inside the rim, so the reading that encloses the others
    // is the likeliest near it when inner density boundaries rank first (stipple).
    constexpr std::size_t kStarts = 3;
    std::vector<Ellipse> starts;
    if (!ranked.empty()) {
      const auto& r = ranked[0].readings;
      starts.assign(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(std::min(kStarts - 1, r.size())));
      const auto largest = std::max_element(r.begin(), r.end(), [](const Ellipse& a, const Ellipse& b) {
        return a.mean_radius() < b.mean_radius();
      });
      if (r.size() > 2 && largest - r.begin() >= 2) {
        starts.push_back(*largest);
      } else if (r.size() > 2) {
        starts.push_back(r[2]);
      }
    } else {
      for (const auto& c : diag.candidates) starts.push_back(c.outline);
    }
    implied = implied_reading(rgb8, starts, opt);
    if (implied) by_marks = fit_or_circle(points_of(implied->t.edges), opt);
    if (by_marks && by_edges) {
      const WorkImage& w = implied->t.w;
      const Ellipse edges_scan = ranked[0].w.to_scan(by_edges->fit);
      const double for_edges = mark_step(implied->marks, w.to_work(edges_scan), 360);
      const double for_marks = mark_step(implied->marks, by_marks->fit, 360);
      // A marks' reading too weakly supported to be accepted does not displace the edges' one.
      const bool weak = outline_result(implied->t, *by_marks, opt).support < marks_min_support(opt);
      if (weak || for_marks < for_edges || same_rim(edges_scan, w.to_scan(by_marks->fit))) by_marks.reset();
    }
  }
  if (ranked.empty() && !by_marks) throw NoSphereError("no sphere found: no candidate outline could be traced");
  std::size_t report = 0;
  CalibResult res;
  if (by_marks) {
    implied->t.report = ranked.empty() ? 0 : ranked[0].report;
    res = outline_result(implied->t, *by_marks, opt);
    res.fit.rim = "marks";
    refuse_weak_rim(implied->t, res.support, marks_min_support(opt), diag);
    report = static_cast<std::size_t>(implied->t.report);
  } else {
    res = outline_result(ranked[0], *by_edges, opt);
    res.fit.rim = "edges";
    refuse_weak_rim(ranked[0], ranked[0].support, opt.min_support, diag);
    report = static_cast<std::size_t>(ranked[0].report);
  }
  res.image_size = rgb8.size();
  res.candidates = static_cast<int>(diag.candidates.size());
  CandidateReport& chosen = diag.candidates[report];
  chosen.chosen = true;
  chosen.outline = res.ellipse;
  chosen.points.clear();
  for (const auto& p : res.used) chosen.points.push_back(p.p);
  try {
    refuse_unless_sphere(rgb8, res, opt);
  } catch (const NoSphereError& e) {
    chosen.verdict = e.what();
    chosen.chosen = false;
    outline_refused = true;
    throw;
  }
  chosen.verdict = by_marks ? "chosen: the rim where its marks fall to the paper" : "chosen";
  res.confidence = assess_confidence(rgb8, res, rival_ratio(ranked), opt.rays);
  res.examined = diag.candidates;
  return res;
}

}  // namespace

CalibResult read_rim(const cv::Mat& rgb8, const CalibOptions& opt, CalibDiagnosis& diag) {
  std::vector<Tracked> ranked = rank_candidates(rgb8, opt, diag);
  // A best-ranked object whose fitted outline is no sphere's rim (a colour swatch, a pattern that
  // out-scores a sphere drawn in marks) gives way to the next separate one, up to kTries of them.
  constexpr int kTries = 3;
  for (int attempt = 1;; ++attempt) {
    bool outline_refused = false;
    try {
      return read_best(rgb8, opt, diag, ranked, outline_refused);
    } catch (const NoSphereError&) {
      if (!outline_refused || ranked.size() < 2 || attempt >= kTries) throw;
      if (ranked[1].edges.empty() && !trace_fine(rgb8, ranked[1], opt)) throw;
      ranked.erase(ranked.begin());
    }
  }
}

CalibResult fit_rim(const cv::Mat& rgb8, const CalibOptions& opt, const std::optional<NoSphereError>& in_sheet) {
  CalibDiagnosis diag;
  try {
    return read_rim(rgb8, opt, diag);
  } catch (const NoSphereError& e) {
    if (in_sheet) throw *in_sheet;
    diag.outcome = e.what();
    throw NoSphereError(e.what(), std::make_shared<const CalibDiagnosis>(std::move(diag)));
  }
}

}  // namespace ss::calib::detail
