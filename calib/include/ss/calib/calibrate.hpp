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

// No sphere in the image, or several about equally good candidates. An InputError (the input is
// unusable as it stands); the app exits with code 4 on it.
class NoSphereError : public ss::InputError {
 public:
  using ss::InputError::InputError;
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
};

struct CalibOptions {
  int size = 256;               // atlas disc diameter in px; the atlas image is size + 2*margin + 1 square
  Shape shape = Shape::Auto;    // outline model
  std::optional<Hint> hint;     // rough disc; candidates must lie near it
  bool refine = true;           // Ceres refinement after the OpenCV fit (off: the OpenCV fit is final)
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
  double min_region_contrast = 6;  // ... by this many luminance levels (0..255): a partial rim on a patterned sheet is no sphere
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
  SurroundingsReport surroundings;  // what lies around the rim, and the paper (also in the atlas)
};

// Finds, fits and rectifies the sphere in an 8-bit RGB image (CV_8UC3). Throws
// std::invalid_argument for bad options or an unusable image type, NoSphereError when no sphere is
// found or when candidates are ambiguous (a hint resolves that).
CalibResult calibrate(const cv::Mat& rgb8, const CalibOptions& options = {});

// The fitted ellipse rectified into an atlas (the affine map that takes the ellipse to a circle of
// diameter `size`, with `margin` px beyond the rim, paper colour estimated outside the ellipse).
StyleAtlas rectify(const cv::Mat& rgb8, const Ellipse& e, int size, int margin);

// Colour evidence across a fitted rim, over 32 angular sectors of 8 rays, in bands of 0.15 of the
// ellipse's radius along each ray: 0.65 and 0.80 (inside), 1.05 and 1.20 (outside), 1.30 (paper).
struct RimEvidence {
  double contrast = 0;   // median over sectors of |mean 0.80 band - mean 1.05 band| (RGB levels): the step across the rim
  double control = 0;    // median over sectors of the larger step between the two inside or the two outside bands
  double snr = 0;        // contrast / max(1, control): ~1 on uniform noise, well above on a drawn rim
  int spill_runs = 0;    // separate runs (a one-sector break closed) of sectors whose 1.05 band has the
                         // inside's colour: |out - in| < 0.35 |in - paper| with |in - paper| > 20
};
RimEvidence rim_evidence(const cv::Mat& rgb8, const Ellipse& e);

// |mean luminance inside 0.9 of the ellipse - mean in the ring 1.1 to 1.4 of it|, clipped to the image.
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

}  // namespace ss::calib
