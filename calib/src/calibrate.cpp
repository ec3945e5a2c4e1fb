#include "ss/calib/calibrate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <iomanip>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

using detail::Candidate;
using detail::RayEdge;
using detail::WorkImage;

std::string_view to_string(Shape s) {
  switch (s) {
    case Shape::Auto: return "auto";
    case Shape::Circle: return "circle";
    case Shape::Ellipse: return "ellipse";
  }
  return "auto";
}

std::string_view to_string(Loss l) { return l == Loss::Huber ? "huber" : "cauchy"; }

Loss parse_loss(std::string_view s, std::string_view field) {
  if (s == "huber") return Loss::Huber;
  if (s == "cauchy") return Loss::Cauchy;
  fail_arg(field, to_display(s), "one of 'huber', 'cauchy'");
}

Shape parse_shape(std::string_view s, std::string_view field) {
  if (s == "auto") return Shape::Auto;
  if (s == "circle") return Shape::Circle;
  if (s == "ellipse") return Shape::Ellipse;
  fail_arg(field, to_display(s), "one of 'auto', 'circle', 'ellipse'");
}

void CalibOptions::check() const {
  check_arg(size >= 16 && size <= 8192, "size", size, "an atlas disc diameter from 16 to 8192 px");
  check_arg(margin >= kMinAtlasMargin && margin <= 1024, "margin", margin,
            "14 to 1024 px (the silhouette pass needs band 10 + window half 2 + patch half 2)");
  check_arg(rays >= 32 && rays <= 16384, "rays", rays, "32 to 16384");
  check_arg(std::isfinite(loss_px) && loss_px > 0 && loss_px <= 100, "loss_px", loss_px, "a scale in (0, 100] px");
  check_arg(final_window_frac >= 0 && final_window_frac <= 0.2, "final_window_frac", final_window_frac, "0 to 0.2");
  check_arg(std::isfinite(inlier_px) && inlier_px > 0 && inlier_px <= 100, "inlier_px", inlier_px, "(0, 100] px");
  check_arg(min_support > 0 && min_support <= 1, "min_support", min_support, "a fraction in (0, 1]");
  check_arg(ambiguity > 0 && ambiguity <= 1, "ambiguity", ambiguity, "a fraction in (0, 1]");
  check_arg(closed_support > 0 && closed_support <= 1, "closed_support", closed_support, "a fraction in (0, 1]");
  check_arg(min_region_contrast >= 0 && min_region_contrast <= 255, "min_region_contrast", min_region_contrast, "0 to 255 levels");
  check_arg(min_axis_ratio > 0 && min_axis_ratio <= 1, "min_axis_ratio", min_axis_ratio, "a fraction in (0, 1]");
  check_arg(min_radius_frac > 0 && min_radius_frac < 0.5, "min_radius_frac", min_radius_frac, "a fraction in (0, 0.5)");
  check_arg(std::isfinite(min_rim_snr) && min_rim_snr >= 0 && min_rim_snr <= 100, "min_rim_snr", min_rim_snr, "0 to 100");
  check_arg(std::isfinite(min_arc_bend) && min_arc_bend >= 0 && min_arc_bend <= 1, "min_arc_bend", min_arc_bend, "0 to 1");
  check_arg(max_spill_runs >= 0 && max_spill_runs <= 32, "max_spill_runs", max_spill_runs, "0 to 32");
  check_arg(max_iterations >= 1 && max_iterations <= 10000, "max_iterations", max_iterations, "1 to 10000");
  if (hint) {
    check_arg(std::isfinite(hint->cx) && std::isfinite(hint->cy) && std::isfinite(hint->r) && hint->r >= 4,
              "hint", cv::Vec3d(hint->cx, hint->cy, hint->r), "finite cx,cy,r with r >= 4 px");
  }
}

namespace {

struct Tracked {
  bool ok = false;
  WorkImage w;
  Ellipse e;                          // tracking fit, work px
  std::vector<RayEdge> edges;         // last pass: the points the fits use (chosen candidate only)
  double r0 = 0;                      // the candidate's radius, scan px (sets the last pass's window)
  std::vector<cv::Point2d> dropped;   // first-pass points off the consensus circle, scan px
  double support = 0;                 // fraction of rays with an inlier
  double score = 0;                   // inlier edge strength per ray x sqrt(radius)
};

std::vector<cv::Point2d> points_of(const std::vector<RayEdge>& edges) {
  std::vector<cv::Point2d> p;
  p.reserve(edges.size());
  for (const auto& e : edges) p.push_back(e.p);
  return p;
}

// An ellipse fit that falls back to a circle when the arc is too short for an ellipse to be sane.
Ellipse tracking_fit(const std::vector<cv::Point2d>& pts, bool circle, const Ellipse& prev) {
  const Ellipse c = detail::fit_circle_lsq(pts);
  if (circle || pts.size() < 12) return c;
  const Ellipse e = detail::fit_ellipse_ams(pts);
  const double r = prev.mean_radius();
  if (!(e.b > 0.6 * e.a) || !std::isfinite(e.cx) || cv::norm(e.center() - prev.center()) > 0.3 * r ||
      std::abs(e.mean_radius() - r) > 0.3 * r) {
    return c;
  }
  return e;
}

std::vector<cv::Point2d> near(const std::vector<cv::Point2d>& pts, const Ellipse& e, double thr) {
  std::vector<cv::Point2d> out;
  for (const auto& p : pts) {
    if (e.distance(p) < thr) out.push_back(p);
  }
  return out;
}

Tracked track(const cv::Mat& rgb8, const Candidate& cand, const CalibOptions& opt) {
  Tracked t;
  t.w = detail::make_work_image(rgb8, cand.center, cand.radius, detail::coarse_factor(cand.radius));
  const Ellipse start = t.w.to_work(Ellipse::circle(cand.center.x, cand.center.y, cand.radius));
  const bool circle = opt.shape == Shape::Circle;
  const double r = start.a;
  // Pass 1: a wide window; a consensus circle drops shadow edges, table edges and clutter.
  auto edges = detail::gather_edges(t.w.coarse, start, opt.rays, 0.2 * r);
  auto pts = points_of(edges);
  const auto in = detail::ransac_circle(pts, std::max(2.0, 0.05 * r), 400);
  if (in.size() < 12) return t;
  std::vector<cv::Point2d> sub;
  std::vector<char> keep(pts.size(), 0);
  for (int i : in) {
    sub.push_back(pts[i]);
    keep[i] = 1;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!keep[i]) t.dropped.push_back(t.w.to_scan(pts[i]));
  }
  Ellipse e = tracking_fit(sub, circle, start);
  for (double thr : {0.03 * r + 1.5, 0.015 * r + 1.5}) {
    auto s = near(pts, e, thr);
    if (s.size() < 12) return t;
    e = tracking_fit(s, circle, e);
  }
  // Pass 2: around the tracked curve, still on the coarse image; it scores the candidate.
  const auto edges2 = detail::gather_edges(t.w.coarse, e, opt.rays, 0.05 * r + 3);
  pts = points_of(edges2);
  {
    auto s = near(pts, e, 0.015 * r + 1.5);
    if (s.size() < 12) return t;
    e = tracking_fit(s, circle, e);
  }
  int support = 0;
  double strength = 0;
  for (const auto& ed : edges2) {
    if (e.distance(ed.p) < 0.015 * r + 1.5) {
      ++support;
      strength += ed.strength;
    }
  }
  // Mean contrast per ray, times sqrt(radius): a highlight or a shading band inside the sphere can
  // be as crisp as the rim, but the rim is the larger circle.
  t.score = strength / opt.rays * std::sqrt(std::max(1.0, t.w.to_scan(e).mean_radius()));
  // Pass 3 (a narrow window on the fine image: the points the fits use) runs in calibrate, on the
  // candidates that can matter only: the fine image is a costly part on a large photo.
  t.e = e;
  t.r0 = cand.radius;
  t.support = static_cast<double>(support) / opt.rays;
  t.ok = true;
  return t;
}

double sum_sq_within(const std::vector<cv::Point2d>& pts, const Ellipse& e, double cap) {
  double s = 0;
  for (const auto& p : pts) s += std::pow(std::min(e.distance(p), cap), 2);
  return s;
}

// An ellipse only when it clearly explains the points better than a circle: a visible
// elongation, an RMS on the ellipse's inliers clearly below the circle's there (kEllipseMaxRmsRatio:
// the drawings' wobbly round rims gain 2-5%, the truly elliptical ones 25% and more), and a BIC gain
// for its two extra parameters on those inliers.
constexpr double kEllipseMaxRmsRatio = 0.9;
bool ellipse_needed(const std::vector<cv::Point2d>& pts, const Ellipse& circle, const Ellipse& ellipse, double cap) {
  if (1.0 - ellipse.b / ellipse.a < 0.002) return false;
  const auto in = near(pts, ellipse, cap);
  const double n = static_cast<double>(in.size());
  if (n < 12) return false;
  const double rss_c = sum_sq_within(in, circle, cap) + 1e-12, rss_e = sum_sq_within(in, ellipse, cap) + 1e-12;
  if (rss_e > kEllipseMaxRmsRatio * kEllipseMaxRmsRatio * rss_c) return false;
  return n * std::log(rss_c / rss_e) > 2 * 2 * std::log(n);
}

// An ellipse on which under this fraction of the traced points lie is not trusted with its two
// extra parameters (hatching around the sphere bends it: StyLit's coloured pencil, 32%; the drawn
// ellipses have 51% and more); `auto` then tracks and fits the rim as a circle from the start.
constexpr double kEllipseMinInlierFrac = 0.4;
bool ellipse_poorly_supported(const std::vector<cv::Point2d>& pts, const Ellipse& ellipse, double cap) {
  return static_cast<double>(near(pts, ellipse, cap).size()) < kEllipseMinInlierFrac * static_cast<double>(pts.size());
}

std::string describe(const Tracked& t) {
  const Ellipse s = t.w.to_scan(t.e);
  std::ostringstream os;
  os.precision(0);
  os << std::fixed << "(" << s.cx << ", " << s.cy << ", r " << s.mean_radius() << ")";
  return os.str();
}

cv::Vec3d bilinear(const cv::Mat& rgb8, cv::Point2d p) {
  const double x = std::clamp(p.x, 0.0, rgb8.cols - 1.001), y = std::clamp(p.y, 0.0, rgb8.rows - 1.001);
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const double fx = x - ix, fy = y - iy;
  const cv::Vec3b* r0 = rgb8.ptr<cv::Vec3b>(iy) + ix;
  const cv::Vec3b* r1 = rgb8.ptr<cv::Vec3b>(iy + 1) + ix;
  cv::Vec3d out;
  for (int k = 0; k < 3; ++k) {
    out[k] = (1 - fy) * ((1 - fx) * r0[0][k] + fx * r0[1][k]) + fy * ((1 - fx) * r1[0][k] + fx * r1[1][k]);
  }
  return out;
}

}  // namespace

RimEvidence rim_evidence(const cv::Mat& rgb8, const Ellipse& e) {
  check_image(rgb8, "image", CV_8UC3);
  constexpr int kSectors = 32, kRaysPerSector = 8, kSamples = 8;
  // Bands in fractions of the ellipse's radius along each ray: two inside, two outside, the paper.
  constexpr double kBand[5] = {0.65, 0.80, 1.05, 1.20, 1.30};
  constexpr double kWidth = 0.15;
  RimEvidence ev;
  std::vector<std::array<cv::Vec3d, 4>> mean(kSectors);
  std::vector<double> across, control;
  std::vector<cv::Vec3d> far;
  for (int s = 0; s < kSectors; ++s) {
    std::array<cv::Vec3d, 4> sum{};
    int n = 0;
    for (int k = 0; k < kRaysPerSector; ++k) {
      const double phi = 2 * std::numbers::pi * (s * kRaysPerSector + k + 0.5) / (kSectors * kRaysPerSector);
      const cv::Point2d u(std::cos(phi), std::sin(phi));
      const double rho = e.radius_along(phi);
      for (int j = 0; j < kSamples; ++j) {
        const double t = (j + 0.5) / kSamples * kWidth;
        for (int b = 0; b < 4; ++b) sum[b] += bilinear(rgb8, e.center() + (kBand[b] + t) * rho * u);
        far.push_back(bilinear(rgb8, e.center() + (kBand[4] + t) * rho * u));
        ++n;
      }
    }
    for (int b = 0; b < 4; ++b) mean[s][b] = sum[b] / n;
    across.push_back(cv::norm(mean[s][1] - mean[s][2]));
    control.push_back(std::max(cv::norm(mean[s][0] - mean[s][1]), cv::norm(mean[s][2] - mean[s][3])));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  ev.contrast = median(across);
  ev.control = median(control);
  ev.snr = ev.contrast / std::max(1.0, ev.control);
  // The paper: the per-channel median of the far ring. A sector "spills" when the colour just
  // outside the rim is much closer to the inside's than the paper is.
  cv::Vec3d paper;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> c;
    for (const auto& v : far) c.push_back(v[k]);
    paper[k] = median(c);
  }
  std::vector<char> spill(kSectors, 0);
  for (int s = 0; s < kSectors; ++s) {
    const double to_paper = cv::norm(mean[s][1] - paper);
    spill[s] = to_paper > 20 && cv::norm(mean[s][2] - mean[s][1]) < 0.35 * to_paper;
  }
  // A one-sector break does not split a run (a shadow's edge wavering across the band).
  std::vector<char> closed = spill;
  for (int s = 0; s < kSectors; ++s) {
    if (!spill[s] && spill[(s + kSectors - 1) % kSectors] && spill[(s + 1) % kSectors]) closed[s] = 1;
  }
  for (int s = 0; s < kSectors; ++s) {
    if (closed[s] && !closed[(s + kSectors - 1) % kSectors]) ++ev.spill_runs;
  }
  spill = closed;
  if (ev.spill_runs == 0 && spill[0]) ev.spill_runs = 1;  // every sector spills
  return ev;
}

namespace {

// How much the traced rim bends compared with the fitted curve: over 40-degree arcs (every 20
// degrees) that have points on at least 60% of their rays, the median of (sagitta of the points'
// middle from the chord through their ends) / (the same on the fitted curve). ~1 on a drawn sphere,
// ~0 on the straight sides of a swatch; 1 when fewer than two arcs are traced.
double arc_bend(const std::vector<BoundaryPoint>& used, const Ellipse& e, int rays) {
  // Points by angle around the centre; arcs of 40 degrees every 20 degrees.
  std::vector<std::pair<double, cv::Point2d>> a;
  for (const auto& p : used) {
    double t = std::atan2(p.p.y - e.cy, p.p.x - e.cx);
    if (t < 0) t += 2 * std::numbers::pi;
    a.push_back({t, p.p});
  }
  std::sort(a.begin(), a.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  const double w = 40 * std::numbers::pi / 180;
  const int need = static_cast<int>(0.6 * rays * 40 / 360);
  std::vector<double> ratios;
  for (int k = 0; k < 18; ++k) {
    const double t0 = k * w / 2;
    std::vector<cv::Point2d> arc;
    for (const auto& [t, p] : a) {
      double d = t - t0;
      if (d < 0) d += 2 * std::numbers::pi;
      if (d < w) arc.push_back(p);
    }
    if (static_cast<int>(arc.size()) < std::max(need, 9)) continue;
    // Sagitta: the middle point's distance from the chord through the ends (each the mean of 3).
    const int n = static_cast<int>(arc.size());
    const cv::Point2d p0 = (arc[0] + arc[1] + arc[2]) / 3, p1 = (arc[n - 1] + arc[n - 2] + arc[n - 3]) / 3;
    const cv::Point2d pm = (arc[n / 2 - 1] + arc[n / 2] + arc[n / 2 + 1]) / 3;
    auto sagitta = [](cv::Point2d q0, cv::Point2d q1, cv::Point2d qm) {
      const cv::Point2d c = q1 - q0;
      const double len = cv::norm(c);
      return len > 0 ? std::abs(c.x * (qm.y - q0.y) - c.y * (qm.x - q0.x)) / len : 0.0;
    };
    // The same for the fitted curve through the points' directions.
    auto on_curve = [&](cv::Point2d q) {
      const double phi = std::atan2(q.y - e.cy, q.x - e.cx);
      return e.center() + e.radius_along(phi) * cv::Point2d(std::cos(phi), std::sin(phi));
    };
    const double expect = sagitta(on_curve(p0), on_curve(p1), on_curve(pm));
    if (expect > 0.5) ratios.push_back(sagitta(p0, p1, pm) / expect);
  }
  if (ratios.size() < 2) return 1.0;  // too few traced arcs to judge
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  return ratios[ratios.size() / 2];
}

}  // namespace

CalibResult calibrate(const cv::Mat& rgb8, const CalibOptions& opt) {
  opt.check();
  check_image(rgb8, "image", CV_8UC3);
  check_arg(rgb8.cols >= 32 && rgb8.rows >= 32, "image size", cv::Size(rgb8.cols, rgb8.rows), "at least 32x32 px");

  std::vector<Candidate> cands;
  if (opt.hint) {
    const Hint& h = *opt.hint;
    cands.push_back({{h.cx, h.cy}, h.r, 1.0});
    for (const auto& c : detail::find_candidates(rgb8, opt.min_radius_frac, 8)) {
      if (cv::norm(c.center - cv::Point2d(h.cx, h.cy)) < 0.4 * h.r && c.radius > 0.7 * h.r && c.radius < 1.4 * h.r) {
        cands.push_back(c);
      }
    }
    if (cands.size() > 3) cands.resize(3);
  } else {
    cands = detail::find_candidates(rgb8, opt.min_radius_frac, 8);
  }
  if (cands.empty()) throw NoSphereError("no sphere found: no round outline in the image");

  std::vector<Tracked> tracked;
  for (const auto& c : cands) {
    Tracked t = track(rgb8, c, opt);
    if (t.ok) tracked.push_back(std::move(t));
  }
  // Ranked by score x support: of two overlapping readings of one object (the rim and a shading
  // band or stroke arc inside it), the one traced around more of its circumference stands.
  std::stable_sort(tracked.begin(), tracked.end(),
                   [](const Tracked& a, const Tracked& b) { return a.score * a.support > b.score * b.support; });
  // Overlapping discs are rival readings of one object (a sphere and its highlight, shading band or
  // shadow): the best scoring one stands for them. Only separate discs can make it ambiguous.
  std::vector<Tracked> distinct;
  for (auto& t : tracked) {
    const Ellipse s = t.w.to_scan(t.e);
    bool dup = false;
    for (const auto& d : distinct) {
      const Ellipse ds = d.w.to_scan(d.e);
      const double r = std::max(s.mean_radius(), ds.mean_radius());
      (void)r;
      if (cv::norm(s.center() - ds.center()) < 0.9 * (s.mean_radius() + ds.mean_radius())) dup = true;
    }
    if (dup) continue;
    // Pass 3 (the fine image, costly on a large photo) only for the candidates that can matter:
    // the best, and rivals scoring high enough to make it ambiguous. Failing it drops the candidate.
    const bool matters = distinct.empty() ||
                         (!opt.hint && t.score * t.support >= opt.ambiguity * distinct[0].score * distinct[0].support &&
                          s.mean_radius() >= 0.5 * distinct[0].w.to_scan(distinct[0].e).mean_radius());
    if (matters) {
      // The fine image may be at a finer scale than the coarse passes' (a large photo): the
      // tracked curve moves to its frame, and so does everything after.
      const int kf = detail::fine_factor(t.r0);
      if (kf != t.w.factor) {
        detail::WorkImage fw = detail::make_work_image(rgb8, s.center(), t.r0, kf, false);
        t.e = fw.to_work(s);
        t.w = std::move(fw);
      }
      detail::make_fine(t.w);
      t.edges = detail::gather_edges(t.w.rgb, t.e, opt.rays, opt.final_window_frac * t.r0 / t.w.factor + 3);
      if (t.edges.size() < 12) continue;
    }
    distinct.push_back(std::move(t));
  }
  if (distinct.empty() || distinct[0].support < opt.min_support) {
    std::ostringstream os;
    os << "no sphere found: the best round outline";
    if (!distinct.empty()) os << " " << describe(distinct[0]) << " has edges on only " << std::lround(100 * distinct[0].support) << "% of its rim";
    else os << " could not be traced";
    os << " (at least " << std::lround(100 * opt.min_support) << "% needed)";
    throw NoSphereError(os.str());
  }
  const Tracked& best = distinct[0];
  if (!opt.hint) {
    const double rb = best.w.to_scan(best.e).mean_radius();
    for (std::size_t i = 1; i < distinct.size(); ++i) {
      const Tracked& o = distinct[i];
      if (o.score * o.support >= opt.ambiguity * best.score * best.support && o.w.to_scan(o.e).mean_radius() >= 0.5 * rb) {
        throw NoSphereError("ambiguous: several candidate spheres are about equally good, " + describe(best) +
                            " and " + describe(o) + "; pass a hint (cx,cy,r) to choose");
      }
    }
  }

  // The fits, in work px.
  const WorkImage& w = best.w;
  const auto pts = points_of(best.edges);
  const double inl = opt.inlier_px;  // work px (scan px unless the sphere's radius exceeds 640 px)
  const Ellipse init_circle = detail::fit_circle_lsq(pts);
  const Ellipse init_ellipse = detail::fit_ellipse_ams(pts);
  bool use_circle = opt.shape == Shape::Circle;
  Ellipse initial = use_circle ? init_circle : init_ellipse;
  Ellipse final_e = initial;
  FitReport rep;
  if (opt.refine) {
    detail::Refined rc, re;
    if (opt.shape != Shape::Ellipse) rc = detail::refine_ceres(pts, init_circle, true, opt.loss == Loss::Cauchy, opt.loss_px, opt.max_iterations);
    if (opt.shape != Shape::Circle) re = detail::refine_ceres(pts, init_ellipse, false, opt.loss == Loss::Cauchy, opt.loss_px, opt.max_iterations);
    if (opt.shape == Shape::Auto && ellipse_poorly_supported(pts, re.e, inl)) {
      CalibOptions as_circle = opt;
      as_circle.shape = Shape::Circle;
      return calibrate(rgb8, as_circle);
    }
    if (opt.shape == Shape::Auto) use_circle = !ellipse_needed(pts, rc.e, re.e, inl);
    const detail::Refined& r = use_circle ? rc : re;
    initial = use_circle ? init_circle : init_ellipse;
    final_e = r.e;
    rep.refined = true;
    rep.iterations = r.iterations;
    rep.initial_cost = r.initial_cost;
    rep.final_cost = r.final_cost;
    rep.solver_report = r.report;
  } else {
    if (opt.shape == Shape::Auto && ellipse_poorly_supported(pts, init_ellipse, inl)) {
      CalibOptions as_circle = opt;
      as_circle.shape = Shape::Circle;
      return calibrate(rgb8, as_circle);
    }
    if (opt.shape == Shape::Auto) use_circle = !ellipse_needed(pts, init_circle, init_ellipse, inl);
    initial = use_circle ? init_circle : init_ellipse;
    final_e = initial;
  }
  rep.shape = use_circle ? "circle" : "ellipse";

  CalibResult res;
  res.image_size = rgb8.size();
  res.candidates = static_cast<int>(distinct.size());
  double ss_fin = 0, ss_init = 0;
  int n_init = 0;
  for (const auto& ed : best.edges) {
    const double d = final_e.distance(ed.p), di = initial.distance(ed.p);
    const BoundaryPoint bp{w.to_scan(ed.p), ed.strength, ed.outline};
    if (d < inl) {
      ss_fin += d * d;
      res.used.push_back(bp);
    } else {
      res.rejected.push_back(bp);
    }
    if (di < inl) {
      ss_init += di * di;
      ++n_init;
    }
  }
  for (const auto& p : best.dropped) res.rejected.push_back({p, 0, false});
  rep.points = static_cast<int>(pts.size());
  rep.inliers = static_cast<int>(res.used.size());
  rep.rms_px = rep.inliers > 0 ? w.factor * std::sqrt(ss_fin / rep.inliers) : 0;
  rep.initial_rms_px = n_init > 0 ? w.factor * std::sqrt(ss_init / n_init) : 0;
  res.fit = rep;
  res.support = static_cast<double>(rep.inliers) / opt.rays;
  res.ellipse = w.to_scan(final_e).normalised();
  res.initial = w.to_scan(initial).normalised();
  if (use_circle) {
    res.ellipse.angle_deg = 0;
    res.initial.angle_deg = 0;
  }
  if (!(res.ellipse.b >= 2) || !std::isfinite(res.ellipse.cx) || !std::isfinite(res.ellipse.cy)) {
    throw NoSphereError("no sphere found: the outline fit degenerated");
  }
  if (res.ellipse.b < opt.min_axis_ratio * res.ellipse.a) {
    std::ostringstream os;
    os << "no sphere found: the best outline is an ellipse of axis ratio " << std::setprecision(2)
       << res.ellipse.b / res.ellipse.a << ", flatter than a drawn sphere (min_axis_ratio " << opt.min_axis_ratio << ")";
    throw NoSphereError(os.str());
  }
  // Without a hint, the rim must stand out from the image's own texture (uniform noise has edges
  // on any circle, but no colour difference across it), the traced arcs must bend like the fitted
  // curve (a swatch's sides are straight), and the disc's colour must not run on past the rim in
  // several separate directions (the corners of a colour swatch).
  if (!opt.hint) {
    const RimEvidence ev = rim_evidence(rgb8, res.ellipse);
    std::ostringstream os;
    os << std::setprecision(4) << "no sphere found: the best outline (" << res.ellipse.cx << ", " << res.ellipse.cy
       << ", r " << res.ellipse.mean_radius() << ") ";
    if (ev.snr < opt.min_rim_snr) {
      os << "differs across its rim no more than within the image on either side of it (step ratio " << std::setprecision(2)
         << ev.snr << " < " << opt.min_rim_snr << ")";
      throw NoSphereError(os.str());
    }
    const double bend = arc_bend(res.used, res.ellipse, opt.rays);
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
  if (res.support < opt.closed_support) {
    const double contrast = region_contrast(rgb8, res.ellipse);
    if (contrast < opt.min_region_contrast) {
      std::ostringstream os;
      os << "no sphere found: the best outline " << std::setprecision(4) << "(" << res.ellipse.cx << ", "
         << res.ellipse.cy << ", r " << res.ellipse.mean_radius() << ") has edges on only "
         << std::lround(100 * res.support) << "% of its rim and its inside has the paper's tone";
      throw NoSphereError(os.str());
    }
  }
  res.atlas = rectify(rgb8, res.ellipse, opt.size, opt.margin);
  return res;
}

double region_contrast(const cv::Mat& rgb8, const Ellipse& e) {
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), s = std::sin(th);
  const double reach = 1.4 * e.a;
  const int x0 = std::max(0, static_cast<int>(e.cx - reach)), x1 = std::min(rgb8.cols - 1, static_cast<int>(e.cx + reach));
  const int y0 = std::max(0, static_cast<int>(e.cy - reach)), y1 = std::min(rgb8.rows - 1, static_cast<int>(e.cy + reach));
  const int step = std::max(1, static_cast<int>(e.a / 100));
  double sum_in = 0, sum_out = 0;
  long n_in = 0, n_out = 0;
  for (int y = y0; y <= y1; y += step) {
    for (int x = x0; x <= x1; x += step) {
      const double dx = x - e.cx, dy = y - e.cy;
      const double u = (c * dx + s * dy) / e.a, v = (-s * dx + c * dy) / e.b;
      const double q = std::sqrt(u * u + v * v);
      const double y_lum = luminance(rgb8.at<cv::Vec3b>(y, x));
      if (q < 0.9) {
        sum_in += y_lum;
        ++n_in;
      } else if (q > 1.1 && q < 1.4) {
        sum_out += y_lum;
        ++n_out;
      }
    }
  }
  if (n_in == 0 || n_out == 0) return 255;  // nothing to compare with: do not refuse on this ground
  return std::abs(sum_in / n_in - sum_out / n_out);
}

cv::Vec3b estimate_paper(const cv::Mat& rgb8, const Ellipse& e) {
  check_image(rgb8, "image", CV_8UC3);
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), s = std::sin(th);
  const double reach = 1.3 * e.a;
  const int x0 = std::max(0, static_cast<int>(e.cx - reach)), x1 = std::min(rgb8.cols - 1, static_cast<int>(e.cx + reach));
  const int y0 = std::max(0, static_cast<int>(e.cy - reach)), y1 = std::min(rgb8.rows - 1, static_cast<int>(e.cy + reach));
  const int step = std::max(1, static_cast<int>(e.a / 100));
  std::vector<std::uint8_t> ch[3];
  for (int y = y0; y <= y1; y += step) {
    for (int x = x0; x <= x1; x += step) {
      const double dx = x - e.cx, dy = y - e.cy;
      const double u = (c * dx + s * dy) / e.a, v = (-s * dx + c * dy) / e.b;
      const double q = std::sqrt(u * u + v * v);
      if (q < 1.08 || q > 1.3) continue;
      const cv::Vec3b p = rgb8.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) ch[k].push_back(p[k]);
    }
  }
  if (ch[0].size() < 16) return estimate_background(rgb8, e.center(), e.mean_radius());
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) {
    auto mid = ch[k].begin() + static_cast<std::ptrdiff_t>(ch[k].size() / 2);
    std::nth_element(ch[k].begin(), mid, ch[k].end());
    out[k] = *mid;
  }
  return out;
}

StyleAtlas rectify(const cv::Mat& rgb8, const Ellipse& ein, int size, int margin) {
  check_image(rgb8, "image", CV_8UC3);
  check_arg(size >= 16 && size <= 8192, "size", size, "16 to 8192 px");
  check_arg(margin >= 0 && margin <= 1024, "margin", margin, "0 to 1024 px");
  const Ellipse e = ein.normalised();
  check_arg(e.b >= 2 && std::isfinite(e.cx) && std::isfinite(e.cy), "ellipse", e.b, "semi-axes >= 2 px");
  StyleAtlas atlas;
  atlas.background = estimate_paper(rgb8, e);
  const double R = 0.5 * size;
  const int S = size + 2 * margin + 1;  // odd: the disc's centre on a pixel centre
  const double ca = 0.5 * (S - 1);
  // Downscale first (area average) when the ellipse is much larger than the atlas disc, so the
  // resampling does not alias; then the scan-to-atlas affine map in the downscaled frame.
  const double reach = e.a * (1.0 + (margin + 2.0) / R) + 4;
  cv::Rect roi(static_cast<int>(std::floor(e.cx - reach)), static_cast<int>(std::floor(e.cy - reach)),
               static_cast<int>(2 * reach) + 2, static_cast<int>(2 * reach) + 2);
  roi &= cv::Rect(0, 0, rgb8.cols, rgb8.rows);
  check_arg(roi.area() > 0, "ellipse", cv::Point2d(e.cx, e.cy), "an ellipse overlapping the image");
  cv::Mat src = rgb8(roi);
  double sx = 1, sy = 1;
  if (e.b > 1.5 * R) {
    const double f = 1.2 * R / e.b;
    cv::Mat small;
    cv::resize(src, small, cv::Size(std::max(1, static_cast<int>(std::lround(src.cols * f))),
                                    std::max(1, static_cast<int>(std::lround(src.rows * f)))),
               0, 0, cv::INTER_AREA);
    sx = static_cast<double>(small.cols) / src.cols;
    sy = static_cast<double>(small.rows) / src.rows;
    src = small;
  }
  // Atlas q -> scan p = centre + R(th) diag(a, b)/R R(th)^T (q - ca): the symmetric affine map.
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), s = std::sin(th);
  const cv::Matx22d Rot(c, -s, s, c);
  const cv::Matx22d M = Rot * cv::Matx22d(e.a / R, 0, 0, e.b / R) * Rot.t();
  cv::Mat mapx(S, S, CV_32F), mapy(S, S, CV_32F);
  for (int y = 0; y < S; ++y) {
    for (int x = 0; x < S; ++x) {
      const cv::Vec2d d = M * cv::Vec2d(x - ca, y - ca);
      const double px = e.cx + d[0] - roi.x, py = e.cy + d[1] - roi.y;
      mapx.at<float>(y, x) = static_cast<float>((px + 0.5) * sx - 0.5);
      mapy.at<float>(y, x) = static_cast<float>((py + 0.5) * sy - 0.5);
    }
  }
  const cv::Scalar bg(atlas.background[0], atlas.background[1], atlas.background[2]);
  cv::remap(src, atlas.rgb, mapx, mapy, cv::INTER_CUBIC, cv::BORDER_CONSTANT, bg);
  atlas.center = {ca, ca};
  atlas.radius = R;
  atlas.margin = margin;
  atlas.check();
  return atlas;
}

nlohmann::json calibration_json(const CalibResult& r, const CalibOptions& opt, const std::string& source_path) {
  nlohmann::json j;
  j["ellipse"] = r.ellipse.to_json();
  j["initial"] = r.initial.to_json();
  j["fit"] = {{"rms_px", r.fit.rms_px},
              {"initial_rms_px", r.fit.initial_rms_px},
              {"inliers", r.fit.inliers},
              {"points", r.fit.points},
              {"iterations", r.fit.iterations},
              {"initial_cost", r.fit.initial_cost},
              {"final_cost", r.fit.final_cost},
              {"refined", r.fit.refined},
              {"shape", r.fit.shape},
              {"loss", std::string(to_string(opt.loss))},
              {"loss_scale_px", opt.loss_px},
              {"support", r.support},
              {"solver_report", r.fit.solver_report}};
  j["calibration"] = {{"size", opt.size},   {"shape", std::string(to_string(opt.shape))}, {"refine", opt.refine},
                      {"margin", opt.margin}, {"rays", opt.rays},  {"candidates", r.candidates}};
  if (opt.hint) j["calibration"]["hint"] = {opt.hint->cx, opt.hint->cy, opt.hint->r};
  j["source"] = {{"size", {r.image_size.width, r.image_size.height}}};
  if (!source_path.empty()) j["source"]["image"] = source_path;
  return j;
}

cv::Mat draw_overlay(const cv::Mat& rgb8, const CalibResult& r) {
  check_image(rgb8, "image", CV_8UC3);
  cv::Mat out = rgb8.clone();
  const int t = std::max(1, static_cast<int>(std::lround(std::min(out.cols, out.rows) / 500.0)));
  auto draw = [&](const Ellipse& e, cv::Scalar col, int thick) {
    constexpr int kShift = 4;
    const double k = 1 << kShift;
    cv::ellipse(out, cv::Point(static_cast<int>(std::lround(e.cx * k)), static_cast<int>(std::lround(e.cy * k))),
                cv::Size(static_cast<int>(std::lround(e.a * k)), static_cast<int>(std::lround(e.b * k))), e.angle_deg, 0,
                360, col, thick, cv::LINE_AA, kShift);
  };
  draw(r.initial, cv::Scalar(40, 90, 255), t);
  for (const auto& p : r.rejected) cv::circle(out, cv::Point(static_cast<int>(std::lround(p.p.x)), static_cast<int>(std::lround(p.p.y))), t + 1, cv::Scalar(255, 0, 0), cv::FILLED, cv::LINE_AA);
  for (const auto& p : r.used) cv::circle(out, cv::Point(static_cast<int>(std::lround(p.p.x)), static_cast<int>(std::lround(p.p.y))), t, cv::Scalar(255, 230, 0), cv::FILLED, cv::LINE_AA);
  draw(r.ellipse, cv::Scalar(0, 220, 0), t);
  const cv::Point c(static_cast<int>(std::lround(r.ellipse.cx)), static_cast<int>(std::lround(r.ellipse.cy)));
  cv::drawMarker(out, c, cv::Scalar(0, 220, 0), cv::MARKER_CROSS, 6 * t + 6, t);
  return out;
}

}  // namespace ss::calib
