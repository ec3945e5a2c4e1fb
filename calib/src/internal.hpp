// Pieces of the calibration shared between its source files (not public API).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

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
  int ray = 0;
  cv::Point2d p;
  double strength = 0;
  bool outline = false;
};
std::vector<RayEdge> gather_edges(const cv::Mat& image, const Ellipse& model, int rays, double window_px);

// Fits. Points in any frame; the result in the same frame.
Ellipse fit_circle_lsq(const std::vector<cv::Point2d>& pts);  // algebraic (Kasa) circle
Ellipse fit_ellipse_ams(const std::vector<cv::Point2d>& pts); // cv::fitEllipseAMS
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

}  // namespace ss::calib::detail
