// What lies around the drawn sphere, read in the atlas's frame (the scan rectified with a wider
// margin), sector by sector (calib/README.md, "What lies around the sphere").
#include "ss/calib/surroundings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/calib/calibrate.hpp"
#include "ss/core/bilinear.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

namespace {

constexpr double kStep = 0.5;          // atlas px between profile samples along a ray
constexpr double kInnerReach = 14;     // px inside the rim a profile starts
constexpr double kOuterReach = 26;     // px outside the rim it ends
constexpr double kRingReach = 8;       // an ink ring's darkest point lies within this of the rim
constexpr double kRingMaxOuter = 10;   // ... and it ends (back above the half level) within this outside
constexpr double kStretchFrom = 7;     // the stretch beyond the ring that must look like paper starts here
constexpr double kStretchTo = 16;      // ... (or ring's end + 2) and ends here (or ring's end + 10): the band read
constexpr int kShortRun = 3;           // a run of banded sectors at most this long is a table's edge, else marks

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

cv::Vec3d median3(const std::vector<cv::Vec3d>& v) {
  cv::Vec3d m;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> ch;
    ch.reserve(v.size());
    for (const auto& x : v) ch.push_back(x[c]);
    m[c] = median(ch);
  }
  return m;
}

// The rays of one sector, sampled from kInnerReach inside the rim to kOuterReach outside it.
struct Sector {
  std::vector<std::vector<cv::Vec3d>> lab;  // [ray][sample]
  std::vector<std::vector<double>> luma;    // [ray][sample], 0..255
  std::vector<std::vector<char>> valid;     // [ray][sample]: inside the scan
  std::vector<double> profile;              // per sample, the median luminance over the rays
};

double offset_of(std::size_t i) { return -kInnerReach + kStep * static_cast<double>(i); }

// Colour and spread of the samples between offsets from and to (valid ones only).
struct Stretch {
  cv::Vec3d lab;       // median
  cv::Vec3d rgb;       // median
  double spread = 0;   // standard deviation of the luminance
  double valid = 0;    // share of the samples inside the scan
};

Stretch stretch_of(const Sector& s, const cv::Mat& wide, const std::vector<std::vector<cv::Point2d>>& at, double from,
                   double to) {
  std::vector<cv::Vec3d> labs, rgbs;
  double sum = 0, sum2 = 0;
  int n = 0, all = 0;
  for (std::size_t r = 0; r < s.lab.size(); ++r) {
    for (std::size_t i = 0; i < s.lab[r].size(); ++i) {
      const double d = offset_of(i);
      if (d < from || d > to) continue;
      ++all;
      if (!s.valid[r][i]) continue;
      labs.push_back(s.lab[r][i]);
      rgbs.push_back(Bilinear(wide.cols, wide.rows, at[r][i]).read_vec3d(wide));
      sum += s.luma[r][i];
      sum2 += s.luma[r][i] * s.luma[r][i];
      ++n;
    }
  }
  Stretch st;
  st.valid = all ? static_cast<double>(n) / all : 0;
  if (n == 0) return st;
  st.lab = median3(labs);
  st.rgb = median3(rgbs);
  st.spread = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  return st;
}

// An ink ring along the rim in a sector's profile: its darkest point within kRingReach of the rim is
// at least min_contrast below the paper, and the run darker than half way to the paper around it
// ends within kRingMaxOuter outside the rim but at least 1 px out (ink on the paper's side, not the
// sphere's own dark edge). `sure` when the sphere is lighter again just inside the run: then its
// inner end is the ring's; on the sphere's dark side the run goes on into the sphere, and the
// ring's inner end is taken from the sure sectors (classify_surroundings).
struct Ring {
  double inner = 0, outer = 0;  // px from the rim, negative inside
  bool sure = false;
};

std::optional<Ring> ink_ring(const std::vector<double>& p, double paper, double min_contrast) {
  std::size_t lo = p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(offset_of(i)) <= kRingReach && (lo == p.size() || p[i] < p[lo])) lo = i;
  }
  const double darkest = p[lo];
  if (paper - darkest < min_contrast) return std::nullopt;
  const double half = 0.5 * (darkest + paper);
  std::size_t out = lo, in = lo;
  while (out + 1 < p.size() && p[out + 1] < half) ++out;
  while (in > 0 && p[in - 1] < half) --in;
  Ring r;
  r.outer = offset_of(out) + 0.5 * kStep;
  r.inner = offset_of(in) - 0.5 * kStep;
  if (r.outer < 1.0 || r.outer > kRingMaxOuter) return std::nullopt;
  std::vector<double> inside;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (offset_of(i) >= r.inner - 6 && offset_of(i) <= r.inner - 1) inside.push_back(p[i]);
  }
  r.sure = in > 0 && !inside.empty() && median(inside) > half;
  return r;
}

// The paper sample: the square of the scan (at the atlas's scale) off the sphere whose mean colour
// is nearest the paper's, its luminance spread counted at half weight.
void take_paper_sample(const cv::Mat& rgb8, const Ellipse& e, double scale, const cv::Vec3d& paper_lab, int side,
                       SurroundingsReport& out) {
  cv::Mat small;
  cv::resize(rgb8, small, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_CUBIC);
  cv::Mat f, lab;
  small.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(f, lab, cv::COLOR_RGB2Lab);
  cv::Mat sum, sq;
  cv::integral(lab, sum, sq, CV_64F, CV_64F);
  const double reach = 1.15 * e.a * scale;  // keep the sphere and its near band out
  const cv::Point2d centre((e.cx + 0.5) * scale - 0.5, (e.cy + 0.5) * scale - 0.5);
  for (int n = std::min(side, std::min(small.cols, small.rows) - 4); n >= 16; n = n * 3 / 4) {
    double best = 1e300;
    cv::Rect pick;
    const int step = std::max(1, n / 4);
    for (int y = 2; y + n <= small.rows - 2; y += step) {
      for (int x = 2; x + n <= small.cols - 2; x += step) {
        const double nx = std::clamp(centre.x, double(x), double(x + n)), ny = std::clamp(centre.y, double(y), double(y + n));
        if (std::hypot(nx - centre.x, ny - centre.y) < reach) continue;
        const double area = double(n) * n;
        cv::Vec3d mean;
        for (int c = 0; c < 3; ++c) {
          mean[c] = (sum.at<cv::Vec3d>(y + n, x + n)[c] - sum.at<cv::Vec3d>(y, x + n)[c] - sum.at<cv::Vec3d>(y + n, x)[c] +
                     sum.at<cv::Vec3d>(y, x)[c]) / area;
        }
        const double l2 = (sq.at<cv::Vec3d>(y + n, x + n)[0] - sq.at<cv::Vec3d>(y, x + n)[0] -
                           sq.at<cv::Vec3d>(y + n, x)[0] + sq.at<cv::Vec3d>(y, x)[0]) / area;
        const double spread = std::sqrt(std::max(0.0, l2 - mean[0] * mean[0]));
        const double score = cv::norm(mean - paper_lab) + 0.5 * spread;
        if (score < best) {
          best = score;
          pick = cv::Rect(x, y, n, n);
        }
      }
    }
    if (pick.area() > 0) {
      out.paper = small(pick).clone();
      out.paper_window = cv::Rect(static_cast<int>(std::lround(pick.x / scale)), static_cast<int>(std::lround(pick.y / scale)),
                                  static_cast<int>(std::lround(n / scale)), static_cast<int>(std::lround(n / scale)));
      return;
    }
  }
}

}  // namespace

void SurroundingsOptions::check() const {
  check_arg(sectors >= 8 && sectors <= 720, "sectors", sectors, "8 to 720");
  check_arg(rays_per_sector >= 1 && rays_per_sector <= 64, "rays_per_sector", rays_per_sector, "1 to 64");
  check_arg(std::isfinite(mode_tolerance) && mode_tolerance > 0 && mode_tolerance <= 100, "mode_tolerance", mode_tolerance, "(0, 100] Lab units");
  check_arg(std::isfinite(min_colour_tolerance) && min_colour_tolerance > 0 && min_colour_tolerance <= 100,
            "min_colour_tolerance", min_colour_tolerance, "(0, 100] Lab units");
  check_arg(std::isfinite(min_texture_tolerance) && min_texture_tolerance > 0 && min_texture_tolerance <= 255,
            "min_texture_tolerance", min_texture_tolerance, "(0, 255] levels");
  check_arg(std::isfinite(min_ink_contrast) && min_ink_contrast > 0 && min_ink_contrast <= 255, "min_ink_contrast",
            min_ink_contrast, "(0, 255] levels");
  check_arg(paper_px >= 16 && paper_px <= 1024, "paper_px", paper_px, "16 to 1024 px");
}

SurroundingsReport classify_surroundings(const cv::Mat& rgb8, const Ellipse& ein, int size, const SurroundingsOptions& o) {
  o.check();
  check_image(rgb8, "image", CV_8UC3);
  check_arg(size >= 16 && size <= 8192, "size", size, "16 to 8192 px");
  const Ellipse e = ein.normalised();
  const double R = 0.5 * size;
  const int margin = static_cast<int>(std::ceil(kOuterReach)) + 4;
  const cv::Mat wide = rectify(rgb8, e, size, margin).rgb;
  const double ca = 0.5 * (wide.cols - 1);
  // Where an atlas point lies in the scan: centre + R(angle) diag(a, b)/R R(angle)^T (q - ca), as rectify maps it.
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), sn = std::sin(th);
  const cv::Matx22d rot(c, -sn, sn, c);
  const cv::Matx22d M = rot * cv::Matx22d(e.a / R, 0, 0, e.b / R) * rot.t();
  auto inside_scan = [&](cv::Point2d q) {
    const cv::Vec2d d = M * cv::Vec2d(q.x - ca, q.y - ca);
    const double x = e.cx + d[0], y = e.cy + d[1];
    return x >= 0 && y >= 0 && x <= rgb8.cols - 1 && y <= rgb8.rows - 1;
  };

  // Sample every sector's rays.
  const int samples = static_cast<int>(std::lround((kInnerReach + kOuterReach) / kStep)) + 1;
  const int S = o.sectors, K = o.rays_per_sector;
  std::vector<Sector> sectors(static_cast<std::size_t>(S));
  std::vector<std::vector<std::vector<cv::Point2d>>> where(static_cast<std::size_t>(S));
  for (int s = 0; s < S; ++s) {
    Sector& sec = sectors[static_cast<std::size_t>(s)];
    auto& at = where[static_cast<std::size_t>(s)];
    for (int k = 0; k < K; ++k) {
      const double phi = 2 * std::numbers::pi * (s * K + k + 0.5) / (S * K);
      const cv::Point2d u(std::cos(phi), -std::sin(phi));  // counter-clockwise with y up
      sec.lab.emplace_back();
      sec.luma.emplace_back();
      sec.valid.emplace_back();
      at.emplace_back();
      cv::Mat ray(samples, 1, CV_32FC3), lab;
      for (int i = 0; i < samples; ++i) {
        const cv::Point2d q(ca + (R + offset_of(static_cast<std::size_t>(i))) * u.x, ca + (R + offset_of(static_cast<std::size_t>(i))) * u.y);
        const cv::Vec3d rgb = Bilinear(wide.cols, wide.rows, q).read_vec3d(wide);
        ray.at<cv::Vec3f>(i, 0) = cv::Vec3f(rgb / 255.0);
        sec.luma.back().push_back(0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2]);
        sec.valid.back().push_back(inside_scan(q) ? 1 : 0);
        at.back().push_back(q);
      }
      cv::cvtColor(ray, lab, cv::COLOR_RGB2Lab);
      for (int i = 0; i < samples; ++i) sec.lab.back().push_back(cv::Vec3d(lab.at<cv::Vec3f>(i, 0)));
    }
    for (int i = 0; i < samples; ++i) {
      std::vector<double> v;
      for (int k = 0; k < K; ++k) v.push_back(sec.luma[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)]);
      sec.profile.push_back(median(v));
    }
  }

  // The paper: the colour beyond the rim that most sectors share (within mode_tolerance).
  std::vector<Stretch> near(static_cast<std::size_t>(S));
  for (int s = 0; s < S; ++s) near[static_cast<std::size_t>(s)] = stretch_of(sectors[static_cast<std::size_t>(s)], wide, where[static_cast<std::size_t>(s)], kStretchFrom, kStretchTo);
  int mode = 0, most = -1;
  for (int s = 0; s < S; ++s) {
    int n = 0;
    for (int t = 0; t < S; ++t) n += cv::norm(near[static_cast<std::size_t>(s)].lab - near[static_cast<std::size_t>(t)].lab) < o.mode_tolerance;
    if (n > most) most = n, mode = s;
  }
  std::vector<cv::Vec3d> member_lab, member_rgb;
  std::vector<double> member_luma;
  for (int t = 0; t < S; ++t) {
    if (cv::norm(near[static_cast<std::size_t>(mode)].lab - near[static_cast<std::size_t>(t)].lab) >= o.mode_tolerance) continue;
    member_lab.push_back(near[static_cast<std::size_t>(t)].lab);
    member_rgb.push_back(near[static_cast<std::size_t>(t)].rgb);
  }
  const cv::Vec3d paper_lab = median3(member_lab), paper_rgb = median3(member_rgb);
  const double paper_luma = 0.299 * paper_rgb[0] + 0.587 * paper_rgb[1] + 0.114 * paper_rgb[2];

  // Each sector: its ring, then the stretch beyond it against the paper.
  struct Reading {
    std::optional<Ring> ring;
    Stretch beyond;
  };
  std::vector<Reading> read(static_cast<std::size_t>(S));
  std::vector<double> spreads, member_distances;
  for (int s = 0; s < S; ++s) {
    Reading& r = read[static_cast<std::size_t>(s)];
    r.ring = ink_ring(sectors[static_cast<std::size_t>(s)].profile, paper_luma, o.min_ink_contrast);
    const double end = r.ring ? r.ring->outer : 1.0;
    r.beyond = stretch_of(sectors[static_cast<std::size_t>(s)], wide, where[static_cast<std::size_t>(s)],
                          std::max(kStretchFrom, end + 2), std::max(kStretchTo, end + 10));
    spreads.push_back(r.beyond.spread);
    const double d = cv::norm(r.beyond.lab - paper_lab);
    if (cv::norm(near[static_cast<std::size_t>(s)].lab - near[static_cast<std::size_t>(mode)].lab) < o.mode_tolerance) member_distances.push_back(d);
  }
  // Where the rings begin: the median inner end of the sure ones (the rim's place in the line is
  // the same all around), the rim itself when none is sure.
  std::vector<double> inner_ends;
  for (const Reading& r : read) {
    if (r.ring && r.ring->sure) inner_ends.push_back(r.ring->inner);
  }
  const double ring_inner = inner_ends.empty() ? 0.0 : median(inner_ends);
  SurroundingsReport out;
  out.colour_tolerance = std::max(o.min_colour_tolerance, 3 * median(member_distances));
  out.texture_tolerance = std::max(o.min_texture_tolerance, 3 * median(spreads));
  std::vector<RimKind> kind(static_cast<std::size_t>(S));
  std::vector<char> banded(static_cast<std::size_t>(S), 0);  // the paper's colour with a line or marks across it
  for (int s = 0; s < S; ++s) {
    const Reading& r = read[static_cast<std::size_t>(s)];
    RimSector sec;
    const double distance = cv::norm(r.beyond.lab - paper_lab);
    if (r.beyond.valid < 0.7) {
      sec.kind = RimKind::Marks;  // mostly beyond the scan's edge: nothing drawn there to copy
    } else if (distance < out.colour_tolerance && r.beyond.spread < out.texture_tolerance) {
      sec.kind = r.ring ? RimKind::Outline : RimKind::Paper;
      if (r.ring) sec.outline_px = std::min(64.0, r.ring->outer - (r.ring->sure ? r.ring->inner : std::max(r.ring->inner, ring_inner)));
    } else if (distance >= out.colour_tolerance) {
      sec.kind = r.beyond.lab[0] < paper_lab[0] - 8 ? RimKind::Shadow : RimKind::Backdrop;
    } else {
      sec.kind = RimKind::Marks;
      banded[static_cast<std::size_t>(s)] = 1;
    }
    kind[static_cast<std::size_t>(s)] = sec.kind;
    out.surroundings.sectors.push_back(sec);
  }
  // A short run of banded sectors is a line crossing the band: the table's edge.
  for (int s = 0; s < S; ++s) {
    if (!banded[static_cast<std::size_t>(s)] || banded[static_cast<std::size_t>((s + S - 1) % S)]) continue;
    int n = 0;
    while (n < S && banded[static_cast<std::size_t>((s + n) % S)]) ++n;
    if (n > kShortRun) continue;
    for (int k = 0; k < n; ++k) out.surroundings.sectors[static_cast<std::size_t>((s + k) % S)].kind = RimKind::TableEdge;
  }
  for (int c = 0; c < 3; ++c) out.paper_colour[c] = cv::saturate_cast<std::uint8_t>(paper_rgb[c]);
  take_paper_sample(rgb8, e, R / std::sqrt(e.a * e.b), paper_lab, o.paper_px, out);
  out.surroundings.check();
  return out;
}

nlohmann::json surroundings_json(const SurroundingsReport& r) {
  nlohmann::json j = {{"paper_colour", {r.paper_colour[0], r.paper_colour[1], r.paper_colour[2]}},
                      {"colour_tolerance", r.colour_tolerance},
                      {"texture_tolerance", r.texture_tolerance},
                      {"clean_sectors", r.surroundings.clean_count()},
                      {"sectors", r.surroundings.size()}};
  if (r.paper_window.area() > 0) {
    j["paper_window"] = {r.paper_window.x, r.paper_window.y, r.paper_window.width, r.paper_window.height};
  }
  return j;
}

void draw_surroundings(cv::Mat& overlay, const Ellipse& ein, const SurroundingsReport& r) {
  check_image(overlay, "overlay", CV_8UC3);
  if (!r.surroundings.known()) return;
  const Ellipse e = ein.normalised();
  const int t = std::max(2, static_cast<int>(std::lround(std::min(overlay.cols, overlay.rows) / 150.0)));
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), sn = std::sin(th);
  const cv::Matx22d rot(c, -sn, sn, c);
  const cv::Matx22d M = rot * cv::Matx22d(e.a, 0, 0, e.b) * rot.t();  // unit atlas direction -> scan offset at the rim
  auto at = [&](double angle_deg, double scale) {
    const double a = angle_deg * std::numbers::pi / 180;
    const cv::Vec2d d = M * cv::Vec2d(std::cos(a), -std::sin(a));
    return cv::Point(static_cast<int>(std::lround((e.cx + scale * d[0]) * 16)), static_cast<int>(std::lround((e.cy + scale * d[1]) * 16)));
  };
  auto colour = [](RimKind k) {
    switch (k) {
      case RimKind::Outline: return cv::Scalar(255, 0, 255);
      case RimKind::Paper: return cv::Scalar(255, 255, 255);
      case RimKind::Shadow: return cv::Scalar(0, 0, 0);
      case RimKind::TableEdge: return cv::Scalar(255, 140, 0);
      case RimKind::Backdrop: return cv::Scalar(0, 200, 255);
      case RimKind::Marks: return cv::Scalar(128, 128, 128);
    }
    return cv::Scalar(128, 128, 128);
  };
  const double ring = 1.0 + (3.0 * t) / e.b + 0.04;  // just outside the fit's points
  const double w = r.surroundings.sector_deg();
  for (int pass = 0; pass < 2; ++pass) {  // a dark edge first, then the colours inside it
    for (int s = 0; s < r.surroundings.size(); ++s) {
      std::vector<cv::Point> line;
      for (int k = 0; k <= 8; ++k) line.push_back(at((s + k / 8.0) * w, ring));
      cv::polylines(overlay, line, false, pass == 0 ? cv::Scalar(40, 40, 40) : colour(r.surroundings.sectors[static_cast<std::size_t>(s)].kind),
                    pass == 0 ? t + 2 : t, cv::LINE_AA, 4);
    }
  }
  if (r.paper_window.area() > 0) {
    cv::rectangle(overlay, r.paper_window, cv::Scalar(40, 40, 40), t + 2, cv::LINE_AA);
    cv::rectangle(overlay, r.paper_window, cv::Scalar(255, 255, 255), t, cv::LINE_AA);
  }
}

}  // namespace ss::calib
