// An ellipse in image pixels, in the convention of the calibration files: OpenCV's pixel grid
// (pixel centres at integers, x right, y down); a >= b are the semi-axes; angle_deg is the major
// axis's angle from +x toward +y, in [0, 180).
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace ss::calib {

struct Ellipse {
  double cx = 0, cy = 0;  // centre, px
  double a = 0, b = 0;    // semi-axes, px, a >= b once normalised
  double angle_deg = 0;   // major axis from +x toward +y, [0, 180)

  static Ellipse circle(double cx, double cy, double r) { return {cx, cy, r, r, 0.0}; }
  // From OpenCV's RotatedRect (full axes in size, angle of size.width in degrees).
  static Ellipse from_rotated_rect(const cv::RotatedRect& rr);

  // Swaps axes so that a >= b and wraps the angle into [0, 180).
  Ellipse normalised() const;
  cv::Point2d center() const { return {cx, cy}; }
  double mean_radius() const { return 0.5 * (a + b); }
  // The point at parameter t: centre + R(angle) (a cos t, b sin t).
  cv::Point2d point(double t) const;
  // Distance from the centre to the curve along the unit direction (cos phi, sin phi).
  double radius_along(double phi) const;
  // Euclidean distance from p to the closest point of the curve (Newton on the parameter).
  double distance(cv::Point2d p) const;
  // The 3x3 symmetric conic matrix C with [x y 1] C [x y 1]^T = 0 on the curve.
  cv::Matx33d conic() const;
  // The ellipse of a real conic matrix (throws std::invalid_argument if it is not an ellipse).
  static Ellipse from_conic(const cv::Matx33d& C);
  // The image of this ellipse under the homography H (x' ~ H x): exact, through the conic.
  Ellipse transformed(const cv::Matx33d& H) const;

  nlohmann::json to_json() const;  // {"cx","cy","a","b","angle_deg"}
};

// Largest distance between the two curves' points sampled at 360 angles around the first centre.
double max_radial_difference(const Ellipse& e1, const Ellipse& e2);

}  // namespace ss::calib
