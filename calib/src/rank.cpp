// Ranking the candidate spheres: each traced, ranked by score x support, overlapping readings of
// one object merged, the best (and any rival that could make it ambiguous) traced on the fine
// image; the refusals of the ranking (no candidate, too little rim, two about equal spheres).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

// The hint and the detected candidates near it, or the detected candidates.
std::vector<Candidate> candidates(const cv::Mat& rgb8, const CalibOptions& opt) {
  std::vector<Candidate> cands;
  if (opt.hint) {
    const Hint& h = *opt.hint;
    cands.push_back({{h.cx, h.cy}, h.r, 1.0});
    if (h.tolerance > 0) return cands;  // a tolerance: the search stays within it (track.cpp)
    for (const auto& c : find_candidates(rgb8, opt.min_radius_frac, 8)) {
      if (cv::norm(c.center - cv::Point2d(h.cx, h.cy)) < h.centre_tolerance() && c.radius > h.min_radius() &&
          c.radius < h.max_radius()) {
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
  return t.rank >= ambiguity * best.rank && scan_radius(t) >= 0.5 * scan_radius(best);
}

// How much a candidate's rim stands out from the image around it, as a factor of its rank: a circle
// traced inside hatching or stipple has edges all round but no step across it (a step ratio about
// 1), a drawn rim 2 and more.
double rim_factor(double snr) {
  const double t = std::clamp((snr - 1.2) / (2.4 - 1.2), 0.0, 1.0);
  return std::max(0.02, t * t * (3 - 2 * t));
}

std::string describe(const Tracked& t) {
  const Ellipse s = t.w.to_scan(t.e);
  std::ostringstream os;
  os.precision(0);
  os << std::fixed << "(" << s.cx << ", " << s.cy << ", r " << s.mean_radius() << ")";
  return os.str();
}

std::string percent(double f) { return std::to_string(std::lround(100 * f)) + "%"; }

// The verdicts of the ranking: each refusal is written into the diagnosis before it is thrown.
void refuse_ambiguous(const std::vector<Tracked>& distinct, const CalibOptions& opt, CalibDiagnosis& diag) {
  auto verdict = [&](const Tracked& t, const std::string& v) { diag.candidates[static_cast<std::size_t>(t.report)].verdict = v; };
  for (std::size_t i = 1; i < distinct.size(); ++i) {
    verdict(distinct[i], "a separate outline ranked below the best (" + percent(distinct[i].rank / distinct[0].rank) + " of its rank)");
  }
  if (opt.hint) return;  // the hint has chosen
  for (std::size_t i = 1; i < distinct.size(); ++i) {
    if (rivals(distinct[i], distinct[0], opt.ambiguity)) {
      verdict(distinct[0], "ambiguous with " + describe(distinct[i]));
      verdict(distinct[i], "ambiguous with " + describe(distinct[0]) + ": a separate outline scoring " +
                               percent(distinct[i].rank / distinct[0].rank) +
                               " of it (" + percent(opt.ambiguity) + " makes it ambiguous)");
      throw NoSphereError("ambiguous: several candidate spheres are about equally good, " + describe(distinct[0]) +
                          " and " + describe(distinct[i]) + "; pass a hint (cx,cy,r) to choose");
    }
  }
}

}  // namespace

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
  const double window = opt.final_window_frac * t.r0 / t.w.factor + 3;
  t.edges = gather_edges(t.w.rgb, t.e, opt.rays, window);
  return t.edges.size() >= 12;
}

void refuse_weak_rim(const Tracked& best, double support, double needed, CalibDiagnosis& diag) {
  if (support >= needed) return;
  diag.candidates[static_cast<std::size_t>(best.report)].verdict =
      "edges on only " + percent(support) + " of its rim (" + percent(needed) + " needed)";
  throw NoSphereError("no sphere found: the best round outline " + describe(best) + " has edges on only " + percent(support) +
                      " of its rim (at least " + percent(needed) + " needed)");
}

std::vector<Tracked> rank_candidates(const cv::Mat& rgb8, const CalibOptions& opt, CalibDiagnosis& diag) {
  std::vector<Tracked> tracked;
  std::vector<Ellipse> untraced;
  for (const auto& c : candidates(rgb8, opt)) {
    CandidateReport rep;
    rep.outline = Ellipse::circle(c.center.x, c.center.y, c.radius);
    if (auto t = track(rgb8, c, opt)) {
      t->rim_snr = rim_evidence(rgb8, t->w.to_scan(t->e)).snr;
      t->rank = t->score * t->support * rim_factor(t->rim_snr);
      rep.traced = true;
      rep.outline = t->w.to_scan(t->e).normalised();
      rep.score = t->score;
      rep.support = t->support;
      rep.rim_snr = t->rim_snr;
      rep.rank = t->rank;
      rep.points = t->traced;
      t->report = static_cast<int>(diag.candidates.size());
      tracked.push_back(std::move(*t));
    } else {
      rep.verdict = "could not be traced: too few edges on or near its circle";
      untraced.push_back(rep.outline);
    }
    diag.candidates.push_back(std::move(rep));
  }
  // Ranked by score x support x the rim's evidence: of two overlapping readings of one object (the
  // rim and a shading band or stroke arc inside it), the one traced around more of its
  // circumference stands, unless it does not stand out from the marks around it.
  std::stable_sort(tracked.begin(), tracked.end(), [](const Tracked& a, const Tracked& b) { return a.rank > b.rank; });
  // Overlapping discs are rival readings of one object (a sphere and its highlight, shading band or
  // shadow): the best scoring one stands for them. Only separate discs can make it ambiguous.
  std::vector<Tracked> distinct;
  auto overlapping = [&](const Ellipse& s) -> Tracked* {
    for (auto& d : distinct) {
      const Ellipse ds = d.w.to_scan(d.e);
      if (cv::norm(s.center() - ds.center()) < 0.9 * (s.mean_radius() + ds.mean_radius())) return &d;
    }
    return nullptr;
  };
  for (auto& t : tracked) {
    const Ellipse s = t.w.to_scan(t.e);
    CandidateReport& rep = diag.candidates[static_cast<std::size_t>(t.report)];
    if (Tracked* d = overlapping(s)) {
      rep.verdict = "overlaps a better-ranked candidate: another reading of the same object";
      d->readings.push_back(s);
      continue;
    }
    t.readings = {s};
    // Pass 3 (costly on a large photo) only for the candidates that can matter: the best, and
    // rivals scoring high enough to make it ambiguous. Failing it drops the candidate.
    const bool matters = distinct.empty() || (!opt.hint && rivals(t, distinct[0], opt.ambiguity));
    if (matters && !trace_fine(rgb8, t, opt)) {
      rep.verdict = "too few rim points on the fine image";
      continue;
    }
    distinct.push_back(std::move(t));
  }
  for (const Ellipse& u : untraced) {
    if (Tracked* d = overlapping(u)) d->readings.push_back(u);
  }
  refuse_ambiguous(distinct, opt, diag);
  return distinct;
}

double rival_ratio(const std::vector<Tracked>& ranked) {
  if (ranked.size() < 2) return 0;
  return ranked[1].rank / std::max(1e-12, ranked[0].rank);
}

}  // namespace ss::calib::detail
