// Sphere calibration: find the drawn sphere in a scan or photo, fit its outline (an OpenCV initial
// fit, then a robust Ceres refinement) and rectify it into a StyleAtlas.
//
//   ss::calib::CalibOptions opt;                 // defaults suit a scan or phone photo
//   auto res = ss::calib::calibrate(rgb8, opt);  // throws NoSphereError when none or ambiguous
//   ss::save_atlas("atlas.json", res.atlas, ss::calib::calibration_json(res, opt));
//
// The steps (see calib/README.md):
//  1. candidates: a gradient-direction Hough vote on a downscaled colour-gradient image, each
//     candidate centre scored by the fraction of its circumference that carries an edge;
//  2. boundary points: rays from the centre, one sub-pixel edge per ray from the colour-gradient
//     profile (for an ink outline, the middle of the line); points off the tracked curve (cast
//     shadows, clutter, table edges) are rejected;
//  3. initial fit: cv::fitEllipseAMS (or a least-squares circle) on the gathered points;
//  4. refinement: Ceres, geometric point-to-curve distance with a robust (Cauchy or Huber) loss;
//  5. rectification: the affine map taking the ellipse to a circle, resampled into the atlas.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ss/calib/ellipse.hpp"
#include "ss/calib/surroundings.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/check.hpp"

namespace ss::calib {

// One candidate sphere the calibration examined, and what became of it.
struct CandidateReport {
  Ellipse outline;                  // scan px: the traced curve, or the detected circle when it could not be traced
  bool traced = false;              // tracked around its rim (score and support are set)
  double score = 0;                 // rim contrast per ray x sqrt(radius)
  double support = 0;               // fraction of the rays with an edge on the curve
  double rim_snr = 0;               // the colour step across the curve over the steps beside it (RimEvidence::snr)
  double rank = 0;                  // what the candidates are ranked by: score x support x a factor from rim_snr
  bool chosen = false;              // the candidate the calibration went on with
  std::string verdict;              // "chosen", or why it was refused
  std::vector<cv::Point2d> points;  // its traced rim points, scan px
};

// What a calibration examined: every candidate and its verdict; on failure, why it failed.
struct CalibDiagnosis {
  std::vector<CandidateReport> candidates;
  std::string outcome;              // the failure's message; empty on success
};

// No sphere in the image, or several about equally good candidates. An InputError (the input is
// unusable as it stands); the app exits with code 4 on it. Thrown by calibrate() with the
// diagnosis (the candidates and why each was refused), for draw_failure_overlay.
class NoSphereError : public ss::InputError {
 public:
  explicit NoSphereError(const std::string& what, std::shared_ptr<const CalibDiagnosis> diagnosis = nullptr)
      : ss::InputError(what), diagnosis_(std::move(diagnosis)) {}
  const CalibDiagnosis* diagnosis() const { return diagnosis_.get(); }

 private:
  std::shared_ptr<const CalibDiagnosis> diagnosis_;
};

// auto: an ellipse only when the points clearly need one (see README), else a circle.
enum class Shape { Auto, Circle, Ellipse };
std::string_view to_string(Shape s);
Shape parse_shape(std::string_view s, std::string_view field = "shape");

// Robust loss of the Ceres refinement on each point's distance d to the curve, with scale s:
// huber: d^2 up to s, then linear (outliers keep a bounded pull); cauchy: s^2 log(1 + d^2/s^2)
// (outliers' pull fades to nothing: a cast shadow's edge next to the rim stops mattering).
enum class Loss { Huber, Cauchy };
std::string_view to_string(Loss l);
Loss parse_loss(std::string_view s, std::string_view field = "loss");

// Where the sphere roughly is, in scan pixels; resolves ambiguity and skips the search.
struct Hint {
  double cx = 0, cy = 0, r = 0;
  // How far the rim may lie from the hinted circle, px: its centre within `tolerance` of (cx, cy)
  // and its mean radius within r +- tolerance. 0: the default, the centre within 0.4 r and the
  // radius from 0.7 r to 1.4 r.
  double tolerance = 0;
  // The hinted circle's centre distance allowed, and the radius range allowed.
  double centre_tolerance() const { return tolerance > 0 ? tolerance : 0.4 * r; }
  double min_radius() const { return tolerance > 0 ? r - tolerance : 0.7 * r; }
  double max_radius() const { return tolerance > 0 ? r + tolerance : 1.4 * r; }
};

// A photographed sheet's perspective, found from the sheet's four corners or from a frame drawn
// around the sphere: the homography from the rectified sheet (a view of the sheet, or of the
// frame's inside, with square pixels, about as many as the photo gives it) to the scan.
struct SheetView {
  std::string source;                // "sheet corners" or "drawn frame"
  std::array<cv::Point2d, 4> quad;   // the corners found, scan px: the sheet's edges' (or the frame line's middle's) intersections, clockwise from the top left
  cv::Matx33d image_from_sheet = cv::Matx33d::eye();  // rectified sheet px -> scan px
  cv::Size size;                     // the rectified view, px
  double focal_px = 0;               // the camera's focal length told by the quad's vanishing points (principal point at the scan's centre); 0 when they cannot tell it (a tilt about one of the sheet's axes) and a typical phone's was assumed
  double tilt_deg = 0;               // the sheet's tilt from the camera's axis at that focal length
  cv::Point2d to_image(cv::Point2d sheet) const;
  cv::Point2d to_sheet(cv::Point2d image) const;
};

// Finds the sheet's corners, or failing that a frame drawn on it, in a photo: the view that undoes
// its perspective, or nothing when neither is visible whole (a scan, a sheet running out of the
// photo) or the quadrilateral is barely tilted (within half a percent of a rectangle seen straight on).
std::optional<SheetView> find_sheet(const cv::Mat& rgb8);
// The rectified view itself: the scan resampled through image_from_sheet (bilinear), `size` px.
cv::Mat rectified_sheet(const cv::Mat& rgb8, const SheetView& view);

struct CalibOptions {
  int size = 256;               // atlas disc diameter in px; the atlas image is size + 2*margin + 1 square
  Shape shape = Shape::Auto;    // outline model
  std::optional<Hint> hint;     // rough disc; candidates must lie near it
  bool refine = true;           // Ceres refinement after the OpenCV fit (off: the OpenCV fit is final)
  bool find_sheet = true;       // photos: undo the perspective when the sheet's corners or a drawn frame are in view (see SheetView)
  int margin = 16;              // atlas px beyond the rim; >= 14 = band 10 + window half 2 + patch half 2
  int rays = 720;               // boundary rays around the centre (one point per ray at most)
  // Distances below are in px of the working image: the scan itself, or the scan downscaled by the
  // integer factor that brings a sphere of radius over 640 px back to at most 320 px.
  Loss loss = Loss::Cauchy;     // robust loss of the refinement (see Loss)
  double loss_px = 1.0;         // its scale
  double final_window_frac = 0.05;  // final point search: +- this fraction of the radius (+3 px) around the tracked curve
  double inlier_px = 2.5;       // a point within this distance of the final curve is an inlier
  double min_support = 0.35;    // fewer inlier rays than this fraction: no sphere
  double closed_support = 0.6;  // below this rim support the disc must also differ in tone from the paper around it
  double min_region_contrast = 6;  // ... by this many levels (0..255, RMS over the channels; region_contrast): a partial rim on a patterned sheet is no sphere
  double min_axis_ratio = 0.7;  // a flatter fit (b/a) is no sphere: a sheet seen more than ~45 deg off its normal loses too much resolution to rectify, and ruled lines fit flat ellipses
  double min_rim_snr = 1.6;     // without a hint: the colour step across the rim over the steps beside it (RimEvidence::snr); below: no sphere (uniform noise)
  double min_arc_bend = 0.5;    // without a hint: median over the traced 40-degree arcs of (sagitta of the points / the fitted curve's); below: no sphere (a swatch's straight sides)
  int max_spill_runs = 2;       // without a hint: more separate runs of sectors where the inside's colour continues past the rim than this: no sphere (a swatch's corners; a shadow of the sphere's own colour is one run)
  double ambiguity = 0.85;      // a distinct candidate scoring above this fraction of the best: ambiguous
  double min_radius_frac = 0.04;  // smallest sphere radius searched, fraction of the image's short side
  int max_iterations = 50;      // Ceres iterations

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// Margin needed by the silhouette pass: band + window/2 + patch/2 (10 + 2 + 2 for the defaults).
inline constexpr int kMinAtlasMargin = 14;

struct FitReport {
  std::string shape;            // "circle" or "ellipse", the model finally used
  std::string rim;              // what the points are: "edges" (the strongest colour edge along each ray; a drawn
                                // line's middle) or "marks" (where the marks inside the rim fall to the paper, outermost)
  bool refined = false;         // Ceres ran
  int iterations = 0;           // Ceres iterations (0 when not refined)
  double initial_cost = 0;      // Ceres cost at the OpenCV fit
  double final_cost = 0;        // Ceres cost at the solution
  double rms_px = 0;            // RMS geometric distance of the inliers to the final curve
  double initial_rms_px = 0;    // the same for the initial curve and its own inliers
  int inliers = 0;              // points within inlier_px of the final curve
  int points = 0;               // boundary points the fits used
  std::string solver_report;    // Ceres's BriefReport, or "" when not refined
};

struct BoundaryPoint {
  cv::Point2d p;                // scan px
  double strength = 0;          // edge contrast (colour gradient norm)
  bool outline = false;         // taken as the middle of a drawn line
};

// How far to trust a calibration, from the evidence of its rim: a value from 0 to 1 (the product
// of the factors calib/README.md lists), the figures it comes from, and one line for a person.
struct Confidence {
  double value = 0;
  std::string level;             // "high" (value >= 0.7), "medium" (>= 0.4) or "low"
  double support = 0;            // fraction of the rays with a point on the fitted rim
  double largest_gap_deg = 0;    // the widest arc of the rim with no point on it (where the rim is only implied)
  double rms_px = 0;             // the points' RMS distance to the fitted rim, scan px
  double rim_snr = 0;            // the colour step across the rim over the steps beside it (RimEvidence::snr)
  double rival = 0;              // the best separate rival's score x support over the chosen one's; 0 when none
  std::string line() const;      // "confidence 0.91 (high): rim seen on 87% of the rays, ..."
};

struct CalibResult {
  StyleAtlas atlas;
  Ellipse ellipse;              // final (refined unless refine = false), scan px, normalised
  Ellipse initial;              // the OpenCV fit, scan px, normalised
  FitReport fit;
  std::vector<BoundaryPoint> used;      // inliers of the final curve
  std::vector<BoundaryPoint> rejected;  // gathered but off the curve, or dropped as shadow/clutter
  double support = 0;           // fraction of rays with an inlier point
  int candidates = 0;           // distinct candidate spheres examined
  cv::Size image_size;          // the scan's size
  Confidence confidence;
  std::vector<CandidateReport> examined;  // every candidate examined, the chosen one included, with its verdict
  // A photographed sheet whose perspective was undone: the view the fit was made in, and the rim
  // there (a circle unless the drawing's own is not). `ellipse` is its image in the scan, the atlas
  // is resampled through the view's homography.
  std::optional<SheetView> sheet;
  Ellipse sheet_ellipse;
  SurroundingsReport surroundings;  // what lies around the rim, and the paper (also in the atlas)
};

// Finds, fits and rectifies the sphere in an 8-bit RGB image (CV_8UC3). Throws
// std::invalid_argument for bad options or an unusable image type, NoSphereError when no sphere is
// found or when candidates are ambiguous (a hint resolves that).
CalibResult calibrate(const cv::Mat& rgb8, const CalibOptions& options = {});

// The fitted ellipse rectified into an atlas (the affine map that takes the ellipse to a circle of
// diameter `size`, with `margin` px beyond the rim, paper colour estimated outside the ellipse).
StyleAtlas rectify(const cv::Mat& rgb8, const Ellipse& e, int size, int margin);
// The same for a rim fitted in a sheet's rectified view: the affine map takes the view's ellipse to
// the atlas's circle and the view's homography takes it on to the scan, so the perspective across
// the disc is undone too.
StyleAtlas rectify(const cv::Mat& rgb8, const Ellipse& sheet_ellipse, const cv::Matx33d& image_from_sheet, int size,
                   int margin);

// Colour evidence across a fitted rim, over 32 angular sectors of 8 rays, in bands of 0.15 of the
// ellipse's radius along each ray: 0.65 and 0.80 (inside), 1.05 and 1.20 (outside), 1.30 (paper).
struct RimEvidence {
  double contrast = 0;   // median over sectors of |mean 0.80 band - mean 1.05 band| (RGB levels): the step across the rim
  double control = 0;    // median over sectors of the larger step between the two inside or the two outside bands
  double snr = 0;        // contrast / max(1, control): ~1 on uniform noise, well above on a drawn rim
  int spill_runs = 0;    // separate runs (a one-sector break closed) of sectors whose 1.05 band has the
                         // inside's colour: |out - in| < 0.35 |in - paper| with |in - paper| > 20, the
                         // paper the far ring's median over the 7 sectors around (uneven light moves it)
};
RimEvidence rim_evidence(const cv::Mat& rgb8, const Ellipse& e);

// How far the disc's colour is from the paper's, levels (RMS over the channels, so a grey step's own
// size): the per-channel median over 16 angular sectors of the disc (inside 0.9 of the ellipse) of
// their mean colour against the same over the ring 1.1 to 1.4 of it (a shadow along a few sectors
// moves neither), clipped to the image.
double region_contrast(const cv::Mat& rgb8, const Ellipse& e);

// Median colour of a ring just outside the ellipse (1.08 to 1.3 of its size), clipped to the image.
cv::Vec3b estimate_paper(const cv::Mat& rgb8, const Ellipse& e);

// The calibration fields for save_atlas's `extra`: "ellipse", "initial", "fit", "calibration"
// (options and support), "surroundings_found" (surroundings_json), "source" (image size and,
// when given, path).
nlohmann::json calibration_json(const CalibResult& r, const CalibOptions& options,
                                const std::string& source_path = "");

// The scan with the fitted outline (green), the initial fit (blue), used points (yellow), rejected
// points (red) and the surroundings (draw_surroundings) drawn on it, for a person to check. RGB,
// same size as the scan.
cv::Mat draw_overlay(const cv::Mat& rgb8, const CalibResult& r);

// The scan after a failed calibration (NoSphereError::diagnosis): every candidate examined, numbered,
// its outline and traced points drawn in its own colour, and below the scan a legend saying why
// each was refused. RGB, the scan's width, taller by the legend.
cv::Mat draw_failure_overlay(const cv::Mat& rgb8, const CalibDiagnosis& d);

}  // namespace ss::calib
