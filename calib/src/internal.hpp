// Pieces of the calibration shared between its source files (not public API).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/calib/calibrate.hpp"
#include "ss/calib/ellipse.hpp"

namespace ss::calib::detail {

// A rough sphere: centre and radius in scan px, and its score: the mean over angle bins of the
// strongest radially aligned edge (Lab units per px) at that radius, 0 where none.
struct Candidate {
  cv::Point2d center;
  double radius = 0;
  double score = 0;
};

// Gradient-direction Hough vote on the scan downscaled to a long side of at most 384 px, using
// the colour (Lab, Di Zenzo) gradient so that a lit side of the paper's lightness but another hue
// still votes. Distinct candidates, best first.
std::vector<Candidate> find_candidates(const cv::Mat& rgb8, double min_radius_frac, int max_candidates);

// The scan cropped around a candidate, downscaled by an integer factor (see fine_factor and
// coarse_factor), blurred, as float RGB 0..255.
struct WorkImage {
  cv::Mat rgb;            // CV_32FC3, blurred a little (sigma 0.8 px): where the rim points come from;
                          // empty until make_fine (only the chosen candidate needs it)
  cv::Mat small8;         // the 8-bit crop at work scale (a view into the scan when factor = 1)
  cv::Mat coarse;         // CV_32FC3, blurred at ~1/60 of the radius: hatching and grain average out
  int factor = 1;         // scan px per work px
  cv::Point2i offset;     // crop origin in work px (the crop starts at factor*offset in scan px)
  cv::Point2d to_scan(cv::Point2d w) const {
    return {factor * (w.x + offset.x + 0.5) - 0.5, factor * (w.y + offset.y + 0.5) - 0.5};
  }
  cv::Point2d to_work(cv::Point2d s) const {
    return {(s.x + 0.5) / factor - 0.5 - offset.x, (s.y + 0.5) / factor - 0.5 - offset.y};
  }
  Ellipse to_scan(const Ellipse& e) const;
  Ellipse to_work(const Ellipse& e) const;
};
// Work scale for the rim points the fits use (a radius of at most ~320 px) and for tracking and
// scoring, which need less (at most ~240 px, so that a large photo's coarse passes are cheaper).
int fine_factor(double radius);
int coarse_factor(double radius);
// The crop around (center, radius) at `factor`; `coarse` fills w.coarse too.
WorkImage make_work_image(const cv::Mat& rgb8, cv::Point2d center, double radius, int factor, bool coarse = true);
// Fills w.rgb from w.small8.
void make_fine(WorkImage& w);

// One sub-pixel edge per ray (where one is found) within +-window px of the model's curve along
// the ray from the model's centre; work px.
struct RayEdge {
  cv::Point2d p;
  double strength = 0;
  bool outline = false;
};
std::vector<RayEdge> gather_edges(const cv::Mat& image, const Ellipse& model, int rays, double window_px);
std::vector<cv::Point2d> points_of(const std::vector<RayEdge>& edges);

// Fits. Points in any frame; the result in the same frame.
Ellipse fit_circle_lsq(const std::vector<cv::Point2d>& pts);  // algebraic (Kasa) circle
Ellipse fit_ellipse_ams(const std::vector<cv::Point2d>& pts); // cv::fitEllipseAMS
// The points within `threshold` px of the curve, in their order.
std::vector<cv::Point2d> points_near(const std::vector<cv::Point2d>& pts, const Ellipse& e, double threshold);
// RANSAC circle (seeded, deterministic): indices of the inliers within `threshold` px.
std::vector<int> ransac_circle(const std::vector<cv::Point2d>& pts, double threshold, int iterations);

struct Refined {
  Ellipse e;
  int iterations = 0;
  double initial_cost = 0;
  double final_cost = 0;
  std::string report;
};
// Ceres: geometric distance of every point to the curve, Huber (or Cauchy) loss with scale
// loss_px; axes as exp(log a) so that they stay positive. circle = one radius, no angle.
Refined refine_ceres(const std::vector<cv::Point2d>& pts, const Ellipse& init, bool circle, bool cauchy,
                     double loss_px, int max_iterations);

// One candidate traced (track.cpp): passes 1 and 2 on the coarse image; pass 3 (the points the
// fits use, on the fine image) runs in rank_candidates, on the candidates that can matter only.
struct Tracked {
  WorkImage w;
  Ellipse e;                          // tracking fit, work px
  std::vector<RayEdge> edges;         // pass 3: the points the fits use (the candidates that matter only)
  double r0 = 0;                      // the candidate's radius, scan px (sets pass 3's window)
  std::vector<cv::Point2d> dropped;   // pass-1 points off the consensus circle, scan px
  double support = 0;                 // fraction of rays with an inlier
  double score = 0;                   // inlier edge strength per ray x sqrt(radius)
  double rim_snr = 0;                 // the colour step across the tracked curve over the steps beside it (RimEvidence::snr)
  double rank = 0;                    // score x support x rim_factor(rim_snr): what the candidates are ranked by
  std::vector<cv::Point2d> traced;    // pass-2 points on the curve, scan px (for the diagnosis)
  int report = -1;                    // its entry in the diagnosis's candidates
  std::vector<Ellipse> readings;      // scan px: its own curve and those of the candidates overlapping it (other readings of the same object)
};
// Empty when the candidate cannot be traced (too few edges on or near it).
std::optional<Tracked> track(const cv::Mat& rgb8, const Candidate& cand, const CalibOptions& opt);

// Marks on paper (implied.cpp): the image of how far each pixel is from the paper's colour, with
// the gaps between marks (hatching, stipple, graphite on the paper's tooth) closed by a disc of
// 2.5% of the radius, blurred a little; work px.
struct MarkImage {
  cv::Mat m;                 // CV_32F, Lab units
  double paper_level = 0;    // its level on the bare paper around the rough circle (the ring's lower quartile)
};
MarkImage mark_image(const cv::Mat& work8, const Ellipse& rough);
// Per ray from the model's centre, within below_px inside to above_px outside its curve: the
// outermost place where the marks fall to near the paper's level and stay low beyond (sub-pixel);
// nothing on a ray whose marks never fall so (bare paper, or a shadow running on past the window).
std::vector<RayEdge> mark_drops(const MarkImage& mi, const Ellipse& model, int rays, double below_px, double above_px);
// The circle through most of the points with none just outside it (RANSAC, seeded; then Ceres),
// within 30% of the rough circle's size and place; nothing when too few points agree.
std::optional<Ellipse> contained_circle(const std::vector<cv::Point2d>& pts, const Ellipse& rough);
// The mean over rays of how far the marks fall across the curve (0 none or no marks, 1 to the
// paper): the evidence an implied rim and an edge-traced one are compared by.
double mark_step(const MarkImage& mi, const Ellipse& e, int rays);

// The implied rim of the sphere whose rough readings are `starts` (scan px): each start's marks
// read along rays, the contained circle of the one with the most evidence traced again closely on
// the fine image. t.w is that fine image, t.e the circle, t.edges the final points.
struct ImpliedReading {
  Tracked t;
  MarkImage marks;           // of t.w
  double evidence = 0;       // mark_step of the circle
};
std::optional<ImpliedReading> implied_reading(const cv::Mat& rgb8, const std::vector<Ellipse>& starts, const CalibOptions& opt);

// The distinct candidates, best first, the best traced by pass 3 (rank.cpp); every candidate
// examined goes into diag.candidates with its verdict (the best's left empty for the steps after).
// Empty when none could be traced. Throws NoSphereError when there is no candidate at all or
// (without a hint) when a separate rival scores about as well.
std::vector<Tracked> rank_candidates(const cv::Mat& rgb8, const CalibOptions& opt, CalibDiagnosis& diag);
// Pass 3 for one candidate: the points the fits use, in a narrow window on the fine image (t.w and
// t.e move to its frame). False when too few points are found.
bool trace_fine(const cv::Mat& rgb8, Tracked& t, const CalibOptions& opt);
// Throws NoSphereError (its verdict in the diagnosis) when the rim read for `best` has support below
// `needed` (opt.min_support for edges, less for marks: marks_min_support).
void refuse_weak_rim(const Tracked& best, double support, double needed, CalibDiagnosis& diag);
// The support a rim read from the marks needs: it has points only where the marks reach the rim
// (none on the lit side where they stop short), so a little less than an edge-traced one.
inline double marks_min_support(const CalibOptions& opt) { return 0.85 * opt.min_support; }
// A separate candidate's score x support over the best's (0 when there is none).
double rival_ratio(const std::vector<Tracked>& ranked);

// The outline fitted to the best candidate's points for opt.shape, in work px (outline.cpp).
struct Outline {
  Ellipse initial;  // the OpenCV fit
  Ellipse fit;      // the refined fit, or the initial one without refinement
  FitReport report; // shape, and the Ceres fields when refined
};
// Empty when opt.shape is auto and the ellipse is too poorly supported to be trusted with its two
// extra parameters: then the whole calibration runs again as a circle.
std::optional<Outline> fit_outline(const std::vector<cv::Point2d>& pts, const CalibOptions& opt);
// The result of the fit in scan px: the curves, the used and rejected points, the RMS and support.
CalibResult outline_result(const Tracked& best, const Outline& outline, const CalibOptions& opt);

// Throws NoSphereError when the fitted outline is degenerate or flat, or is not a sphere's rim by
// the evidence around it (refusals.cpp).
void refuse_unless_sphere(const cv::Mat& rgb8, const CalibResult& res, const CalibOptions& opt);
// How much the traced rim bends compared with the fitted curve (evidence.cpp, see refusals.cpp).
double arc_bend(const std::vector<BoundaryPoint>& used, const Ellipse& e, int rays);

// The rim read for the best candidate, by its edges or its marks, refused or accepted, without the
// atlas (reading.cpp). Throws NoSphereError, its verdicts written into diag.
CalibResult read_rim(const cv::Mat& rgb8, const CalibOptions& opt, CalibDiagnosis& diag);
// read_rim with its own diagnosis, which a refusal carries out; `in_sheet`, when set, the refusal of
// the sheet's rectified view, thrown instead (the one a person can act on).
CalibResult fit_rim(const cv::Mat& rgb8, const CalibOptions& opt, const std::optional<NoSphereError>& in_sheet);
// The calibration in the rectified view of a sheet whose corners or frame are in view (through_sheet.cpp),
// mapped back to the scan, atlas included; nothing when there is no such view (opt.find_sheet off,
// a scan) or no sphere was found in it, `refusal` then set to why.
std::optional<CalibResult> calibrate_through_sheet(const cv::Mat& rgb8, const CalibOptions& opt,
                                                   std::optional<NoSphereError>& refusal);

// The confidence of a fitted, accepted outline (confidence.cpp); `rival` from rival_ratio.
Confidence assess_confidence(const cv::Mat& rgb8, const CalibResult& res, double rival, int rays);
// The widest arc of the ellipse, degrees around its centre, with none of the points on it.
double largest_gap_deg(const std::vector<BoundaryPoint>& used, const Ellipse& e);

}  // namespace ss::calib::detail
