// Curve fits: the OpenCV initial fits, a seeded RANSAC circle for gross outliers, and the Ceres
// refinement (geometric distance, Cauchy or Huber loss, positive axes by construction).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <ceres/ceres.h>
#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ss/core/rng.hpp"

namespace ss::calib::detail {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

bool circumcircle(cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d& centre, double& r) {
  const double d = 2 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
  if (std::abs(d) < 1e-9) return false;
  const double a2 = a.dot(a), b2 = b.dot(b), c2 = c.dot(c);
  centre = {(a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d,
            (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d};
  r = cv::norm(a - centre);
  return std::isfinite(r);
}

// |p - c| - r : the exact geometric distance to a circle.
struct CircleResidual {
  CircleResidual(double x, double y) : x_(x), y_(y) {}
  template <class T>
  bool operator()(const T* c, T* res) const {  // c = {cx, cy, log r}
    const T dx = T(x_) - c[0], dy = T(y_) - c[1];
    res[0] = ceres::sqrt(dx * dx + dy * dy + T(1e-18)) - ceres::exp(c[2]);
    return true;
  }
  double x_, y_;
};

// p - (centre + R(theta) (a cos t, b sin t)) with a point's own parameter t: at the optimum the
// residual is the point's orthogonal distance to the ellipse.
struct EllipseResidual {
  EllipseResidual(double x, double y) : x_(x), y_(y) {}
  template <class T>
  bool operator()(const T* e, const T* t, T* res) const {  // e = {cx, cy, log a, log b, theta}
    const T a = ceres::exp(e[2]), b = ceres::exp(e[3]);
    const T c = ceres::cos(e[4]), s = ceres::sin(e[4]);
    const T ex = a * ceres::cos(t[0]), ey = b * ceres::sin(t[0]);
    res[0] = T(x_) - (e[0] + c * ex - s * ey);
    res[1] = T(y_) - (e[1] + s * ex + c * ey);
    return true;
  }
  double x_, y_;
};

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_SCHUR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-10;
  o.parameter_tolerance = 1e-10;
  o.gradient_tolerance = 1e-12;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

}  // namespace

Ellipse fit_circle_lsq(const std::vector<cv::Point2d>& pts) {
  cv::Point2d m(0, 0);
  for (const auto& p : pts) m += p;
  m *= 1.0 / std::max<std::size_t>(1, pts.size());
  cv::Mat A(static_cast<int>(pts.size()), 3, CV_64F), b(static_cast<int>(pts.size()), 1, CV_64F);
  for (int i = 0; i < A.rows; ++i) {
    const cv::Point2d q = pts[i] - m;
    A.at<double>(i, 0) = 2 * q.x;
    A.at<double>(i, 1) = 2 * q.y;
    A.at<double>(i, 2) = 1;
    b.at<double>(i) = q.dot(q);
  }
  cv::Mat x;
  cv::solve(A, b, x, cv::DECOMP_SVD);
  const double cx = x.at<double>(0), cy = x.at<double>(1);
  const double r = std::sqrt(std::max(0.0, x.at<double>(2) + cx * cx + cy * cy));
  return Ellipse::circle(cx + m.x, cy + m.y, r);
}

Ellipse fit_ellipse_ams(const std::vector<cv::Point2d>& pts) {
  std::vector<cv::Point2f> f;
  cv::Point2d m(0, 0);
  for (const auto& p : pts) m += p;
  m *= 1.0 / std::max<std::size_t>(1, pts.size());
  for (const auto& p : pts) f.emplace_back(static_cast<float>(p.x - m.x), static_cast<float>(p.y - m.y));
  const cv::RotatedRect rr = cv::fitEllipseAMS(f);
  Ellipse e = Ellipse::from_rotated_rect(rr);
  e.cx += m.x;
  e.cy += m.y;
  return e;
}

std::vector<cv::Point2d> points_near(const std::vector<cv::Point2d>& pts, const Ellipse& e, double threshold) {
  std::vector<cv::Point2d> out;
  for (const auto& p : pts) {
    if (e.distance(p) < threshold) out.push_back(p);
  }
  return out;
}

std::vector<int> ransac_circle(const std::vector<cv::Point2d>& pts, double threshold, int iterations) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> best;
  if (n < 3) return best;
  ss::Rng rng(0x5eed);
  auto inliers_of = [&](cv::Point2d c, double r) {
    std::vector<int> in;
    for (int i = 0; i < n; ++i) {
      if (std::abs(cv::norm(pts[i] - c) - r) < threshold) in.push_back(i);
    }
    return in;
  };
  for (int it = 0; it < iterations; ++it) {
    const int i = static_cast<int>(rng.below(n)), j = static_cast<int>(rng.below(n)), k = static_cast<int>(rng.below(n));
    if (i == j || j == k || i == k) continue;
    cv::Point2d c;
    double r;
    if (!circumcircle(pts[i], pts[j], pts[k], c, r)) continue;
    auto in = inliers_of(c, r);
    if (in.size() > best.size()) best = std::move(in);
  }
  // Polish on the consensus set.
  for (int round = 0; round < 2 && best.size() >= 3; ++round) {
    std::vector<cv::Point2d> sub;
    for (int i : best) sub.push_back(pts[i]);
    const Ellipse c = fit_circle_lsq(sub);
    auto in = inliers_of(c.center(), c.a);
    if (in.size() < best.size()) break;
    best = std::move(in);
  }
  return best;
}

Refined refine_ceres(const std::vector<cv::Point2d>& pts, const Ellipse& init, bool circle, bool cauchy,
                     double loss_px, int max_iterations) {
  Refined out;
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss huber(loss_px);
  ceres::CauchyLoss cauchy_loss(loss_px);
  ceres::LossFunction* loss = cauchy ? static_cast<ceres::LossFunction*>(&cauchy_loss) : &huber;
  ceres::Solver::Summary summary;
  if (circle) {
    double c[3] = {init.cx, init.cy, std::log(std::max(1e-6, init.mean_radius()))};
    for (const auto& p : pts) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CircleResidual, 1, 3>(new CircleResidual(p.x, p.y)),
                               loss, c);
    }
    ceres::Solve(solver_options(max_iterations), &problem, &summary);
    out.e = Ellipse::circle(c[0], c[1], std::exp(c[2]));
  } else {
    const Ellipse e0 = init.normalised();
    double e[5] = {e0.cx, e0.cy, std::log(std::max(1e-6, e0.a)), std::log(std::max(1e-6, e0.b)), e0.angle_deg / kDeg};
    std::vector<double> t(pts.size());
    const double c = std::cos(e[4]), s = std::sin(e[4]);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double dx = pts[i].x - e0.cx, dy = pts[i].y - e0.cy;
      t[i] = std::atan2((-s * dx + c * dy) / e0.b, (c * dx + s * dy) / e0.a);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<EllipseResidual, 2, 5, 1>(new EllipseResidual(pts[i].x, pts[i].y)), loss,
          e, &t[i]);
    }
    ceres::Solve(solver_options(max_iterations), &problem, &summary);
    out.e = Ellipse{e[0], e[1], std::exp(e[2]), std::exp(e[3]), e[4] * kDeg}.normalised();
  }
  out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.report = summary.BriefReport();
  return out;
}

}  // namespace ss::calib::detail
