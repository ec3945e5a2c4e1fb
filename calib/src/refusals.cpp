// The refusals of a fitted outline: a degenerate or flat fit, and, by the evidence around it, an
// outline that is no sphere's rim (uniform noise, a colour swatch, a partial arc on a patterned
// sheet).
#include <cmath>
#include <iomanip>
#include <sstream>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

void refuse_degenerate_or_flat(const Ellipse& e, const CalibOptions& opt) {
  if (!(e.b >= 2) || !std::isfinite(e.cx) || !std::isfinite(e.cy)) {
    throw NoSphereError("no sphere found: the outline fit degenerated");
  }
  if (e.b < opt.min_axis_ratio * e.a) {
    std::ostringstream os;
    os << "no sphere found: the best outline is an ellipse of axis ratio " << std::setprecision(2) << e.b / e.a
       << ", flatter than a drawn sphere (min_axis_ratio " << opt.min_axis_ratio << ")";
    throw NoSphereError(os.str());
  }
}

// Without a hint, the rim must stand out from the image's own texture (uniform noise has edges
// on any circle, but no colour difference across it), the traced arcs must bend like the fitted
// curve (a swatch's sides are straight), and the disc's colour must not run on past the rim in
// several separate directions (the corners of a colour swatch).
void refuse_unlike_a_rim(const cv::Mat& rgb8, const CalibResult& res, const CalibOptions& opt) {
  const Ellipse& e = res.ellipse;
  const RimEvidence ev = rim_evidence(rgb8, e);
  std::ostringstream os;
  os << std::setprecision(4) << "no sphere found: the best outline (" << e.cx << ", " << e.cy << ", r "
     << e.mean_radius() << ") ";
  if (ev.snr < opt.min_rim_snr) {
    os << "differs across its rim no more than within the image on either side of it (step ratio " << std::setprecision(2)
       << ev.snr << " < " << opt.min_rim_snr << ")";
    throw NoSphereError(os.str());
  }
  const double bend = arc_bend(res.used, e, opt.rays);
  if (bend < opt.min_arc_bend) {
    os << "is not round: its traced arcs are straighter than the circle (bend " << std::setprecision(2) << bend
       << " < " << opt.min_arc_bend << ": a swatch's sides); pass a hint to take it anyway";
    throw NoSphereError(os.str());
  }
  if (ev.spill_runs > opt.max_spill_runs) {
    os << "is not round: its inside colour continues past it in " << ev.spill_runs
       << " separate directions (a swatch or other polygon); pass a hint to take it anyway";
    throw NoSphereError(os.str());
  }
}

// A closed rim (an outline, a sphere all round) needs nothing more; a rim seen only in part must
// bound a region of its own tone, or it is a pattern on the sheet (ruled lines, hatching).
void refuse_partial_rim_of_paper_tone(const cv::Mat& rgb8, const CalibResult& res, const CalibOptions& opt) {
  if (res.support >= opt.closed_support) return;
  const Ellipse& e = res.ellipse;
  if (region_contrast(rgb8, e) < opt.min_region_contrast) {
    std::ostringstream os;
    os << "no sphere found: the best outline " << std::setprecision(4) << "(" << e.cx << ", " << e.cy << ", r "
       << e.mean_radius() << ") has edges on only " << std::lround(100 * res.support)
       << "% of its rim and its inside has the paper's tone";
    throw NoSphereError(os.str());
  }
}

// A hint with a tolerance: the fit must lie within it.
void refuse_outside_hint(const Ellipse& e, const CalibOptions& opt) {
  if (!opt.hint || opt.hint->tolerance <= 0) return;
  const Hint& h = *opt.hint;
  const double dc = cv::norm(e.center() - cv::Point2d(h.cx, h.cy)), dr = e.mean_radius() - h.r;
  if (dc <= h.tolerance && std::abs(dr) <= h.tolerance) return;
  std::ostringstream os;
  os << std::setprecision(4) << "no sphere found within the hint's tolerance: the best outline (" << e.cx << ", " << e.cy
     << ", r " << e.mean_radius() << ") lies " << std::setprecision(2) << std::fixed << dc << " px from the hinted centre, its radius "
     << dr << " px from the hinted one (tolerance " << h.tolerance << " px)";
  throw NoSphereError(os.str());
}

}  // namespace

void refuse_unless_sphere(const cv::Mat& rgb8, const CalibResult& res, const CalibOptions& opt) {
  refuse_degenerate_or_flat(res.ellipse, opt);
  refuse_outside_hint(res.ellipse, opt);
  if (!opt.hint) refuse_unlike_a_rim(rgb8, res, opt);
  refuse_partial_rim_of_paper_tone(rgb8, res, opt);
}

}  // namespace ss::calib::detail
