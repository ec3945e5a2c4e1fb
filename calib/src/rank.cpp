// Ranking the candidate spheres: each traced, ranked by score x support, overlapping readings of
// one object merged, the best (and any rival that could make it ambiguous) traced on the fine
// image; the refusals of the ranking (no candidate, too little rim, two about equal spheres).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

// The hint and the detected candidates near it, or the detected candidates.
std::vector<Candidate> candidates(const cv::Mat& rgb8, const CalibOptions& opt) {
  std::vector<Candidate> cands;
  if (opt.hint) {
    const Hint& h = *opt.hint;
    cands.push_back({{h.cx, h.cy}, h.r, 1.0});
    for (const auto& c : find_candidates(rgb8, opt.min_radius_frac, 8)) {
      if (cv::norm(c.center - cv::Point2d(h.cx, h.cy)) < 0.4 * h.r && c.radius > 0.7 * h.r && c.radius < 1.4 * h.r) {
        cands.push_back(c);
      }
    }
    if (cands.size() > 3) cands.resize(3);
  } else {
    cands = find_candidates(rgb8, opt.min_radius_frac, 8);
  }
  if (cands.empty()) throw NoSphereError("no sphere found: no round outline in the image");
  return cands;
}

double scan_radius(const Tracked& t) { return t.w.to_scan(t.e).mean_radius(); }

// A separate candidate that scores close enough to the best, at no less than half its size, to
// make the choice ambiguous.
bool rivals(const Tracked& t, const Tracked& best, double ambiguity) {
  return t.score * t.support >= ambiguity * best.score * best.support && scan_radius(t) >= 0.5 * scan_radius(best);
}

// Pass 3: the points the fits use, in a narrow window on the fine image. The fine image may be at
// a finer scale than the coarse passes' (a large photo): the tracked curve moves to its frame, and
// so does everything after. False when too few points are found.
bool trace_fine(const cv::Mat& rgb8, Tracked& t, const CalibOptions& opt) {
  const int kf = fine_factor(t.r0);
  if (kf != t.w.factor) {
    const Ellipse s = t.w.to_scan(t.e);
    WorkImage fw = make_work_image(rgb8, s.center(), t.r0, kf, false);
    t.e = fw.to_work(s);
    t.w = std::move(fw);
  }
  make_fine(t.w);
  t.edges = gather_edges(t.w.rgb, t.e, opt.rays, opt.final_window_frac * t.r0 / t.w.factor + 3);
  return t.edges.size() >= 12;
}

std::string describe(const Tracked& t) {
  const Ellipse s = t.w.to_scan(t.e);
  std::ostringstream os;
  os.precision(0);
  os << std::fixed << "(" << s.cx << ", " << s.cy << ", r " << s.mean_radius() << ")";
  return os.str();
}

void refuse_weak_or_ambiguous(const std::vector<Tracked>& distinct, const CalibOptions& opt) {
  if (distinct.empty() || distinct[0].support < opt.min_support) {
    std::ostringstream os;
    os << "no sphere found: the best round outline";
    if (!distinct.empty()) os << " " << describe(distinct[0]) << " has edges on only " << std::lround(100 * distinct[0].support) << "% of its rim";
    else os << " could not be traced";
    os << " (at least " << std::lround(100 * opt.min_support) << "% needed)";
    throw NoSphereError(os.str());
  }
  if (opt.hint) return;  // the hint has chosen
  for (std::size_t i = 1; i < distinct.size(); ++i) {
    if (rivals(distinct[i], distinct[0], opt.ambiguity)) {
      throw NoSphereError("ambiguous: several candidate spheres are about equally good, " + describe(distinct[0]) +
                          " and " + describe(distinct[i]) + "; pass a hint (cx,cy,r) to choose");
    }
  }
}

}  // namespace

std::vector<Tracked> rank_candidates(const cv::Mat& rgb8, const CalibOptions& opt) {
  std::vector<Tracked> tracked;
  for (const auto& c : candidates(rgb8, opt)) {
    if (auto t = track(rgb8, c, opt)) tracked.push_back(std::move(*t));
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
    const bool overlaps = std::any_of(distinct.begin(), distinct.end(), [&](const Tracked& d) {
      const Ellipse ds = d.w.to_scan(d.e);
      return cv::norm(s.center() - ds.center()) < 0.9 * (s.mean_radius() + ds.mean_radius());
    });
    if (overlaps) continue;
    // Pass 3 (costly on a large photo) only for the candidates that can matter: the best, and
    // rivals scoring high enough to make it ambiguous. Failing it drops the candidate.
    const bool matters = distinct.empty() || (!opt.hint && rivals(t, distinct[0], opt.ambiguity));
    if (matters && !trace_fine(rgb8, t, opt)) continue;
    distinct.push_back(std::move(t));
  }
  refuse_weak_or_ambiguous(distinct, opt);
  return distinct;
}

}  // namespace ss::calib::detail
