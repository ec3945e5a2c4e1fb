#include "ss/calib/ellipse.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ss::calib {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
}

Ellipse Ellipse::from_rotated_rect(const cv::RotatedRect& rr) {
  return Ellipse{rr.center.x, rr.center.y, 0.5 * rr.size.width, 0.5 * rr.size.height, rr.angle}.normalised();
}

Ellipse Ellipse::normalised() const {
  Ellipse e = *this;
  if (e.b > e.a) {
    std::swap(e.a, e.b);
    e.angle_deg += 90.0;
  }
  e.angle_deg = std::fmod(e.angle_deg, 180.0);
  if (e.angle_deg < 0) e.angle_deg += 180.0;
  if (e.angle_deg >= 180.0) e.angle_deg -= 180.0;
  return e;
}

cv::Point2d Ellipse::point(double t) const {
  const double th = angle_deg / kDeg, c = std::cos(th), s = std::sin(th);
  const double x = a * std::cos(t), y = b * std::sin(t);
  return {cx + c * x - s * y, cy + s * x + c * y};
}

double Ellipse::radius_along(double phi) const {
  const double th = angle_deg / kDeg;
  const double ux = std::cos(phi - th), uy = std::sin(phi - th);
  return 1.0 / std::sqrt((ux / a) * (ux / a) + (uy / b) * (uy / b));
}

double Ellipse::distance(cv::Point2d p) const {
  const double th = angle_deg / kDeg, c = std::cos(th), s = std::sin(th);
  const double dx = p.x - cx, dy = p.y - cy;
  const double qx = std::abs(c * dx + s * dy), qy = std::abs(-s * dx + c * dy);
  // Closest point in the first quadrant: Newton on the parameter from a few starts.
  double best = 1e300;
  for (double t0 : {std::atan2(a * qy, b * qx), 0.0, std::numbers::pi / 2, std::numbers::pi / 4}) {
    double t = t0;
    for (int i = 0; i < 30; ++i) {
      const double ct = std::cos(t), st = std::sin(t);
      const double f = (a * a - b * b) * st * ct - qx * a * st + qy * b * ct;
      const double df = (a * a - b * b) * (ct * ct - st * st) - qx * a * ct - qy * b * st;
      if (df == 0) break;
      const double step = f / df;
      t = std::clamp(t - step, 0.0, std::numbers::pi / 2);
      if (std::abs(step) < 1e-12) break;
    }
    best = std::min(best, std::hypot(qx - a * std::cos(t), qy - b * std::sin(t)));
  }
  return best;
}

cv::Matx33d Ellipse::conic() const {
  const double th = angle_deg / kDeg, c = std::cos(th), s = std::sin(th);
  // x' = R^T (x - centre); conic diag(1/a^2, 1/b^2, -1) in that frame.
  const cv::Matx33d T(c, s, -(c * cx + s * cy),  //
                      -s, c, -(-s * cx + c * cy),  //
                      0, 0, 1);
  const cv::Matx33d D(1 / (a * a), 0, 0, 0, 1 / (b * b), 0, 0, 0, -1);
  return T.t() * D * T;
}

Ellipse Ellipse::from_conic(const cv::Matx33d& Cin) {
  const cv::Matx33d C = 0.5 * (Cin + Cin.t());
  const cv::Matx22d M(C(0, 0), C(0, 1), C(1, 0), C(1, 1));
  const cv::Vec2d d(C(0, 2), C(1, 2));
  const double det = cv::determinant(M);
  if (!(det > 0)) throw std::invalid_argument("conic is not an ellipse (determinant <= 0)");
  const cv::Vec2d centre = -(M.inv() * d);
  const double f0 = C(2, 2) + d.dot(centre);
  cv::Mat evals, evecs;
  cv::eigen(cv::Mat(M), evals, evecs);  // descending eigenvalues, eigenvectors as rows
  const double l0 = evals.at<double>(0), l1 = evals.at<double>(1);
  const double s0 = -f0 / l0, s1 = -f0 / l1;
  if (!(s0 > 0 && s1 > 0)) throw std::invalid_argument("conic is not a real ellipse");
  // The smaller eigenvalue belongs to the major axis.
  const double vx = evecs.at<double>(1, 0), vy = evecs.at<double>(1, 1);
  Ellipse e{centre[0], centre[1], std::sqrt(s1), std::sqrt(s0), std::atan2(vy, vx) * kDeg};
  return e.normalised();
}

Ellipse Ellipse::transformed(const cv::Matx33d& H) const {
  const cv::Matx33d Hi = H.inv();
  return from_conic(Hi.t() * conic() * Hi);
}

nlohmann::json Ellipse::to_json() const {
  return {{"cx", cx}, {"cy", cy}, {"a", a}, {"b", b}, {"angle_deg", angle_deg}};
}

double max_radial_difference(const Ellipse& e1, const Ellipse& e2) {
  double worst = 0;
  for (int k = 0; k < 360; ++k) {
    const double phi = k * std::numbers::pi / 180.0;
    const cv::Point2d p = e1.center() + e1.radius_along(phi) * cv::Point2d(std::cos(phi), std::sin(phi));
    worst = std::max(worst, e2.distance(p));
  }
  return worst;
}

}  // namespace ss::calib
