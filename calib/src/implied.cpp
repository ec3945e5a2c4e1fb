// Rims that are only implied: a sphere drawn in marks on paper (hatching that stops short of the rim
// on the lit side, stipple whose rim is only where the dots stop, graphite fading into the paper)
// has no edge of its own where the marks stop short, and inside it the marks' own edges are
// everywhere. What it has is marks inside its rim and none outside (but for its shadow): the rim is
// where the marks, their gaps closed, fall to the paper's level and stay there, outermost along each
// ray; where they stop short of it (the lit side) that place lies inside the rim, so the rim is the
// circle through the outermost such places that no others lie just outside of (the marks' convex
// hull, read along rays).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ss/core/rng.hpp"

namespace ss::calib::detail {

namespace {

constexpr double kGapFrac = 0.025;      // the disc closing the gaps between marks, radius over the sphere's
constexpr double kStep = 0.5;           // profile sample spacing, work px
constexpr double kSide = 3.0;           // the levels inside and outside a drop are read this far from it, px
constexpr double kStay = 6.0;           // ... and beyond it the marks must stay low this far, px
constexpr double kMinMarks = 6.0;       // the least Lab distance from the paper that counts as marks
constexpr double kDropTo = 0.45;        // a drop falls to within this fraction of the marks' level above the paper
constexpr double kStayBelow = 0.6;      // and beyond it stays below this fraction

double sample(const cv::Mat& f, cv::Point2d p) {
  if (p.x < 0 || p.y < 0 || p.x > f.cols - 1.001 || p.y > f.rows - 1.001) return std::nan("");
  const int ix = static_cast<int>(p.x), iy = static_cast<int>(p.y);
  const double fx = p.x - ix, fy = p.y - iy;
  const float* r0 = f.ptr<float>(iy) + ix;
  const float* r1 = f.ptr<float>(iy + 1) + ix;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

template <class T>
T median_of(std::vector<T> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The ring 1.25 to 1.5 times the rough circle, sampled every other pixel.
template <class F>
void for_ring(const cv::Mat& img, const Ellipse& e, F f) {
  const double r = e.mean_radius();
  const int x0 = std::max(0, static_cast<int>(e.cx - 1.5 * r)), x1 = std::min(img.cols - 1, static_cast<int>(e.cx + 1.5 * r));
  const int y0 = std::max(0, static_cast<int>(e.cy - 1.5 * r)), y1 = std::min(img.rows - 1, static_cast<int>(e.cy + 1.5 * r));
  for (int y = y0; y <= y1; y += 2) {
    for (int x = x0; x <= x1; x += 2) {
      const double q = std::hypot(x - e.cx, y - e.cy) / r;
      if (q > 1.25 && q < 1.5) f(x, y);
    }
  }
}

}  // namespace

MarkImage mark_image(const cv::Mat& work8, const Ellipse& rough) {
  MarkImage mi;
  cv::Mat f, lab;
  work8.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(f, lab, cv::COLOR_RGB2Lab);
  cv::GaussianBlur(lab, lab, cv::Size(0, 0), 0.8);
  // The paper: the median colour of the lighter half of the ring around (a shadow, a backdrop or
  // a table edge there is darker, or no more than half of it).
  std::vector<cv::Vec3f> ring;
  for_ring(lab, rough, [&](int x, int y) { ring.push_back(lab.at<cv::Vec3f>(y, x)); });
  if (ring.size() < 16) {  // the crop holds no ring: its border then
    for (int x = 0; x < lab.cols; x += 2) ring.push_back(lab.at<cv::Vec3f>(0, x)), ring.push_back(lab.at<cv::Vec3f>(lab.rows - 1, x));
  }
  std::sort(ring.begin(), ring.end(), [](const cv::Vec3f& a, const cv::Vec3f& b) { return a[0] < b[0]; });
  cv::Vec3f paper;
  for (int k = 0; k < 3; ++k) {
    std::vector<float> v;
    for (std::size_t i = ring.size() / 2; i < ring.size(); ++i) v.push_back(ring[i][k]);
    paper[k] = median_of(v);
  }
  mi.m.create(work8.size(), CV_32F);
  for (int y = 0; y < lab.rows; ++y) {
    const cv::Vec3f* in = lab.ptr<cv::Vec3f>(y);
    float* out = mi.m.ptr<float>(y);
    for (int x = 0; x < lab.cols; ++x) {
      const cv::Vec3f d = in[x] - paper;
      out[x] = std::sqrt(d.dot(d));
    }
  }
  const int k = std::clamp(static_cast<int>(std::lround(kGapFrac * rough.mean_radius())), 1, 6);
  cv::morphologyEx(mi.m, mi.m, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * k + 1, 2 * k + 1)));
  cv::GaussianBlur(mi.m, mi.m, cv::Size(0, 0), 1.2);
  std::vector<float> levels;
  for_ring(mi.m, rough, [&](int x, int y) { levels.push_back(mi.m.at<float>(y, x)); });
  if (!levels.empty()) {
    std::nth_element(levels.begin(), levels.begin() + static_cast<std::ptrdiff_t>(levels.size() / 4), levels.end());
    mi.paper_level = levels[levels.size() / 4];
  }
  return mi;
}

std::vector<RayEdge> mark_drops(const MarkImage& mi, const Ellipse& model, int rays, double below_px, double above_px) {
  std::vector<RayEdge> out;
  const double n0 = mi.paper_level;
  const int side = static_cast<int>(kSide / kStep), stay = static_cast<int>(kStay / kStep);
  std::vector<double> A, D;
  for (int i = 0; i < rays; ++i) {
    const double phi = 2 * std::numbers::pi * i / rays;
    const cv::Point2d u(std::cos(phi), std::sin(phi));
    const double rm = model.radius_along(phi);
    const double t0 = std::max(0.0, rm - below_px - kSide - 1), t1 = rm + above_px + kSide + kStay;
    const int m = static_cast<int>((t1 - t0) / kStep) + 1;
    A.assign(static_cast<std::size_t>(m), 0.0);
    int valid = m;
    for (int j = 0; j < m; ++j) {
      A[j] = sample(mi.m, model.center() + (t0 + j * kStep) * u);
      if (std::isnan(A[j])) {
        valid = j;
        break;
      }
    }
    if (valid < 2 * side + 6) continue;
    // The outward drop, a five-tap derivative.
    D.assign(static_cast<std::size_t>(valid), 0.0);
    for (int j = 2; j < valid - 2; ++j) D[j] = (A[j - 2] + A[j - 1] - A[j + 1] - A[j + 2]) / (3 * kStep);
    const int j_lo = std::max(side, static_cast<int>((rm - below_px - t0) / kStep));
    const int j_hi = std::min(valid - side - 1, static_cast<int>((rm + above_px - t0) / kStep));
    for (int j = j_hi; j >= std::max(j_lo, 3); --j) {
      if (!(D[j] > 0 && D[j] >= D[j - 1] && D[j] > D[j + 1])) continue;
      const double in = A[j - side] - n0, after = A[j + side] - n0;
      if (in < kMinMarks || after > kDropTo * in) continue;
      bool low = true;
      for (int k = j + side; k < std::min(valid, j + side + stay) && low; ++k) low = A[k] - n0 <= kStayBelow * in;
      if (!low) continue;
      const double den = D[j - 1] - 2 * D[j] + D[j + 1];
      const double off = den < 0 ? std::clamp(0.5 * (D[j - 1] - D[j + 1]) / den, -0.5, 0.5) : 0.0;
      out.push_back({model.center() + (t0 + (j + off) * kStep) * u, in - after, false});
      break;
    }
  }
  return out;
}

std::optional<Ellipse> contained_circle(const std::vector<cv::Point2d>& pts, const Ellipse& rough) {
  const int n = static_cast<int>(pts.size());
  if (n < 12) return std::nullopt;
  const double r0 = rough.mean_radius(), tau = std::max(1.0, 0.01 * r0);
  ss::Rng rng(0x1a9d);
  long best_score = std::numeric_limits<long>::min();
  Ellipse best;
  for (int it = 0; it < 600; ++it) {
    const int a = static_cast<int>(rng.below(n)), b = static_cast<int>(rng.below(n)), c = static_cast<int>(rng.below(n));
    if (a == b || b == c || a == c) continue;
    const cv::Point2d p1 = pts[a], p2 = pts[b], p3 = pts[c];
    const double d = 2 * (p1.x * (p2.y - p3.y) + p2.x * (p3.y - p1.y) + p3.x * (p1.y - p2.y));
    if (std::abs(d) < 1e-9) continue;
    const double a2 = p1.dot(p1), b2 = p2.dot(p2), c2 = p3.dot(p3);
    const cv::Point2d ce((a2 * (p2.y - p3.y) + b2 * (p3.y - p1.y) + c2 * (p1.y - p2.y)) / d,
                         (a2 * (p3.x - p2.x) + b2 * (p1.x - p3.x) + c2 * (p2.x - p1.x)) / d);
    const double r = cv::norm(p1 - ce);
    if (r < 0.7 * r0 || r > 1.3 * r0 || cv::norm(ce - rough.center()) > 0.3 * r0) continue;
    // On the rim counts for it; just outside it counts against (marks there mean the rim is
    // farther out); well inside is where the marks stopped short, and counts for nothing.
    long score = 0;
    for (const auto& p : pts) {
      const double e = cv::norm(p - ce) - r;
      if (std::abs(e) < tau) ++score;
      else if (e > tau && e < 4 * tau) --score;
    }
    if (score > best_score) best_score = score, best = Ellipse::circle(ce.x, ce.y, r);
  }
  if (best_score < 12) return std::nullopt;
  std::vector<cv::Point2d> in;
  for (const auto& p : pts) {
    if (std::abs(cv::norm(p - best.center()) - best.a) < 2 * tau) in.push_back(p);
  }
  if (in.size() < 12) return std::nullopt;
  return refine_ceres(in, fit_circle_lsq(in), true, true, 1.0, 50).e;
}

double mark_step(const MarkImage& mi, const Ellipse& e, int rays) {
  double sum = 0;
  const double n0 = mi.paper_level;
  for (int i = 0; i < rays; ++i) {
    const double phi = 2 * std::numbers::pi * i / rays;
    const cv::Point2d u(std::cos(phi), std::sin(phi));
    const double rho = e.radius_along(phi);
    double in = 0, out = 0;
    int n = 0;
    for (double t = 1.5; t <= 5.0; t += 0.5, ++n) {
      in += sample(mi.m, e.center() + (rho - t) * u);
      out += sample(mi.m, e.center() + (rho + t) * u);
    }
    in = in / n - n0, out = out / n - n0;
    if (!(in >= kMinMarks) || std::isnan(out)) continue;
    sum += std::clamp((in - out) / in, 0.0, 1.0);
  }
  return sum / rays;
}

std::optional<ImpliedReading> implied_reading(const cv::Mat& rgb8, const std::vector<Ellipse>& starts, const CalibOptions& opt) {
  constexpr int kRays = 360;
  // Each start on the coarse image: its marks along rays from 0.6 to 1.4 of its radius.
  std::optional<Ellipse> best;
  double best_evidence = 0;
  for (const Ellipse& s : starts) {
    const double r = s.mean_radius();
    if (!(r > 4)) continue;
    const WorkImage w = make_work_image(rgb8, s.center(), r, coarse_factor(r), false);
    const Ellipse sw = w.to_work(s);
    const MarkImage mi = mark_image(w.small8, sw);
    const auto drops = mark_drops(mi, sw, kRays, 0.4 * sw.mean_radius(), 0.4 * sw.mean_radius());
    const auto c = contained_circle(points_of(drops), sw);
    if (!c) continue;
    const double ev = mark_step(mi, *c, kRays);
    if (!best || ev > best_evidence) best = w.to_scan(*c), best_evidence = ev;
  }
  if (!best) return std::nullopt;
  // The best traced closely on the fine image, as pass 3 traces an edge.
  ImpliedReading out;
  Tracked& t = out.t;
  t.r0 = best->mean_radius();
  t.w = make_work_image(rgb8, best->center(), t.r0, fine_factor(t.r0), false);
  t.e = t.w.to_work(*best);
  out.marks = mark_image(t.w.small8, t.e);
  const double window = opt.final_window_frac * t.r0 / t.w.factor + 3;
  t.edges = mark_drops(out.marks, t.e, opt.rays, window, window);
  if (t.edges.size() < 12) return std::nullopt;
  out.evidence = mark_step(out.marks, t.e, kRays);
  return out;
}

}  // namespace ss::calib::detail
