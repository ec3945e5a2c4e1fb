// A photographed sheet's perspective: the sheet's four corners (a bright quadrilateral on a darker
// table) or a frame drawn on it (a thin dark quadrilateral), found on a small copy of the photo,
// each side then refined to a sub-pixel line on the photo itself; the homography that takes a
// rectangle of the sheet's proportions to it, the proportions from the camera's focal length as the
// quadrilateral's two vanishing points tell it (its corners are right angles on the sheet).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

cv::Point2d SheetView::to_image(cv::Point2d s) const {
  const cv::Vec3d q = image_from_sheet * cv::Vec3d(s.x, s.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}
cv::Point2d SheetView::to_sheet(cv::Point2d p) const {
  const cv::Vec3d q = image_from_sheet.inv() * cv::Vec3d(p.x, p.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

namespace {

using Quad = std::array<cv::Point2d, 4>;

constexpr double kSmallSide = 512;         // the small copy's long side, px
constexpr double kTypicalFocal = 0.9;      // a phone's focal length over the image diagonal, assumed when the quad cannot tell it
constexpr double kMaxRectifiedPx = 1.5e6;  // the rectified view's largest area: the fit works at a rim radius of at most ~320 px, and the atlas is resampled from the scan itself

// Clockwise (y down) from the corner nearest the image's top left.
Quad ordered(const std::vector<cv::Point2d>& pts) {
  cv::Point2d c(0, 0);
  for (const auto& p : pts) c += p * 0.25;
  std::vector<cv::Point2d> v = pts;
  std::sort(v.begin(), v.end(), [&](cv::Point2d a, cv::Point2d b) { return std::atan2(a.y - c.y, a.x - c.x) < std::atan2(b.y - c.y, b.x - c.x); });
  std::size_t first = 0;
  for (std::size_t i = 1; i < 4; ++i) {
    if (v[i].x + v[i].y < v[first].x + v[first].y) first = i;
  }
  Quad q;
  for (std::size_t i = 0; i < 4; ++i) q[i] = v[(first + i) % 4];
  return q;
}

double interior_angle_deg(cv::Point2d prev, cv::Point2d at, cv::Point2d next) {
  const cv::Point2d a = prev - at, b = next - at;
  return std::acos(std::clamp(a.dot(b) / (cv::norm(a) * cv::norm(b) + 1e-12), -1.0, 1.0)) * 180 / std::numbers::pi;
}

// A convex quadrilateral of sane angles covering a fair part of the image, all four corners inside
// it (at least `border` px from its edges).
bool plausible(const Quad& q, cv::Size img, double min_area_frac, double border) {
  std::vector<cv::Point2f> poly;
  for (const auto& p : q) {
    if (p.x < border || p.y < border || p.x > img.width - 1 - border || p.y > img.height - 1 - border) return false;
    poly.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  if (!cv::isContourConvex(poly)) return false;
  const double area = std::abs(cv::contourArea(poly));
  if (area < min_area_frac * img.area() || area > 0.985 * img.area()) return false;
  for (int i = 0; i < 4; ++i) {
    const double ang = interior_angle_deg(q[(i + 3) % 4], q[i], q[(i + 1) % 4]);
    if (ang < 35 || ang > 145) return false;
  }
  return true;
}

// The quadrilateral a contour outlines (its hull simplified to four corners), when nearly all of the
// contour lies on it.
std::optional<Quad> quad_of(const std::vector<cv::Point>& contour) {
  if (contour.size() < 20) return std::nullopt;
  std::vector<cv::Point> hull, approx;
  cv::convexHull(contour, hull);
  const double perimeter = cv::arcLength(hull, true);
  for (double eps : {0.015, 0.025, 0.04}) {
    cv::approxPolyDP(hull, approx, eps * perimeter, true);
    if (approx.size() <= 4) break;
  }
  if (approx.size() != 4) return std::nullopt;
  std::vector<cv::Point2d> v;
  for (const auto& p : approx) v.emplace_back(p.x, p.y);
  const Quad q = ordered(v);
  int near = 0;
  for (const auto& p : contour) {
    double d = 1e30;
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d a = q[i], b = q[(i + 1) % 4], ab = b - a;
      const double t = std::clamp((cv::Point2d(p) - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
      d = std::min(d, cv::norm(cv::Point2d(p) - (a + t * ab)));
    }
    near += d < 2.5;
  }
  if (near < 0.9 * static_cast<double>(contour.size())) return std::nullopt;
  return q;
}

struct Line {
  cv::Point2d p, dir;  // a point and the unit direction
};

std::optional<cv::Point2d> intersect(const Line& a, const Line& b) {
  const double den = a.dir.x * b.dir.y - a.dir.y * b.dir.x;
  if (std::abs(den) < 1e-9) return std::nullopt;
  const cv::Point2d d = b.p - a.p;
  const double t = (d.x * b.dir.y - d.y * b.dir.x) / den;
  return a.p + t * a.dir;
}

// Total least squares line through points, dropping those over 1 px (then 3 median deviations) off it.
std::optional<Line> fit_line(std::vector<cv::Point2d> pts, std::size_t need) {
  for (int round = 0; round < 3; ++round) {
    if (pts.size() < need) return std::nullopt;
    cv::Point2d m(0, 0);
    for (const auto& p : pts) m += p;
    m *= 1.0 / static_cast<double>(pts.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto& p : pts) {
      const cv::Point2d d = p - m;
      sxx += d.x * d.x, sxy += d.x * d.y, syy += d.y * d.y;
    }
    const double th = 0.5 * std::atan2(2 * sxy, sxx - syy);
    const Line line{m, {std::cos(th), std::sin(th)}};
    std::vector<double> dist;
    for (const auto& p : pts) dist.push_back(std::abs((p - m).cross(line.dir)));
    std::vector<double> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double keep = std::max(0.5, std::min(1.0, 3 * 1.4826 * sorted[sorted.size() / 2]));
    std::vector<cv::Point2d> in;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (dist[i] <= keep) in.push_back(pts[i]);
    }
    if (round == 2 || in.size() == pts.size()) return line;
    pts = std::move(in);
  }
  return std::nullopt;
}

double sample(const cv::Mat& lum, cv::Point2d p) {
  const double x = std::clamp(p.x, 0.0, lum.cols - 1.001), y = std::clamp(p.y, 0.0, lum.rows - 1.001);
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const double fx = x - ix, fy = y - iy;
  const float* r0 = lum.ptr<float>(iy) + ix;
  const float* r1 = lum.ptr<float>(iy + 1) + ix;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

double parabola(double ym, double y0, double yp) {
  const double den = ym - 2 * y0 + yp;
  if (std::abs(den) < 1e-12) return 0;
  return std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5);
}

// One side refined on the full image: across it at points along its middle 80%, the brightening
// step into the sheet (a sheet's edge) or the darkest point (a drawn line), sub-pixel; a line
// through them. Nothing when under 80% of the points show a clear step or line (12 levels).
std::optional<Line> refine_side(const cv::Mat& lum, cv::Point2d a, cv::Point2d b, cv::Point2d inward, bool line_middle,
                                double search) {
  constexpr int kPoints = 48;
  constexpr double kStep = 0.5;
  const cv::Point2d along = (b - a) / cv::norm(b - a);
  cv::Point2d n(-along.y, along.x);
  if (n.dot(inward) < 0) n = -n;
  const int m = static_cast<int>(2 * search / kStep) + 1;
  std::vector<cv::Point2d> pts;
  std::vector<double> prof(static_cast<std::size_t>(m));
  for (int k = 0; k < kPoints; ++k) {
    const cv::Point2d c = a + (0.1 + 0.8 * k / (kPoints - 1.0)) * (b - a);
    for (int j = 0; j < m; ++j) {
      const cv::Point2d p = c + (-search + j * kStep) * n;
      prof[j] = (sample(lum, p - along) + sample(lum, p) + sample(lum, p + along)) / 3;
    }
    int best = -1;
    double best_v = 0;
    if (line_middle) {
      // The darkest point, at least 12 levels below both ends of the profile.
      for (int j = 2; j < m - 2; ++j) {
        const double v = prof[j - 1] + prof[j] + prof[j + 1];
        if (best < 0 || v < best_v) best = j, best_v = v;
      }
      if (best < 2 || best > m - 3) continue;
      const double rim = std::min(prof.front(), prof.back());
      if (prof[best] > rim - 12) continue;
      const double off = parabola(prof[best - 1], prof[best], prof[best + 1]);
      pts.push_back(c + (-search + (best + off) * kStep) * n);
    } else {
      // The steepest brightening into the sheet.
      std::vector<double> d(static_cast<std::size_t>(m), 0.0);
      for (int j = 1; j < m - 1; ++j) d[j] = prof[j + 1] - prof[j - 1];
      for (int j = 2; j < m - 2; ++j) {
        if (best < 0 || d[j] > best_v) best = j, best_v = d[j];
      }
      if (best < 2 || best > m - 3 || prof.back() - prof.front() < 12) continue;
      const double off = parabola(d[best - 1], d[best], d[best + 1]);
      pts.push_back(c + (-search + (best + off) * kStep) * n);
    }
  }
  if (pts.size() < 0.8 * kPoints) return std::nullopt;
  return fit_line(pts, static_cast<std::size_t>(0.6 * kPoints));
}

// The quad's corners refined as the intersections of its refined sides; nothing when a side fails
// or a corner moves implausibly far.
std::optional<Quad> refine_quad(const cv::Mat& lum, const Quad& q, bool line_middle, double search) {
  cv::Point2d centre(0, 0);
  for (const auto& p : q) centre += 0.25 * p;
  std::array<Line, 4> sides;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = q[i], b = q[(i + 1) % 4];
    const auto side = refine_side(lum, a, b, centre - 0.5 * (a + b), line_middle, search);
    if (!side) return std::nullopt;
    sides[i] = *side;
  }
  Quad out;
  for (int i = 0; i < 4; ++i) {
    const auto p = intersect(sides[(i + 3) % 4], sides[i]);
    if (!p || cv::norm(*p - q[i]) > 2 * search) return std::nullopt;
    out[i] = *p;
  }
  return out;
}

// Candidate quads on the small copy: the largest bright region's outline (the sheet) or the
// outlines of thin dark lines (drawn frames), in scan px.
std::vector<Quad> sheet_quads(const cv::Mat& small_lum8, double to_scan) {
  cv::Mat bright;
  cv::threshold(small_lum8, bright, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::morphologyEx(bright, bright, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bright, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::sort(contours.begin(), contours.end(), [](const auto& a, const auto& b) { return cv::contourArea(a) > cv::contourArea(b); });
  std::vector<Quad> out;
  for (std::size_t i = 0; i < std::min<std::size_t>(2, contours.size()); ++i) {
    if (auto q = quad_of(contours[i])) {
      for (auto& p : *q) p = (p + cv::Point2d(0.5, 0.5)) * to_scan - cv::Point2d(0.5, 0.5);
      out.push_back(*q);
    }
  }
  return out;
}
std::vector<Quad> frame_quads(const cv::Mat& small_lum8, double to_scan) {
  cv::Mat closed, hat, lines;
  cv::morphologyEx(small_lum8, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  cv::subtract(closed, small_lum8, hat);
  cv::threshold(hat, lines, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::morphologyEx(lines, lines, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(lines, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  std::sort(contours.begin(), contours.end(), [](const auto& a, const auto& b) { return cv::contourArea(a) > cv::contourArea(b); });
  std::vector<Quad> out;
  for (std::size_t i = 0; i < std::min<std::size_t>(6, contours.size()); ++i) {
    if (cv::contourArea(contours[i]) < 0.08 * small_lum8.total()) break;
    if (auto q = quad_of(contours[i])) {
      for (auto& p : *q) p = (p + cv::Point2d(0.5, 0.5)) * to_scan - cv::Point2d(0.5, 0.5);
      out.push_back(*q);
    }
  }
  return out;
}

// The view of a quad: the homography from a w x h rectangle (an `inset` fraction cut from each
// side) to it, w/h the sheet's proportions at the focal length its vanishing points tell.
SheetView view_of(const Quad& q, cv::Size img, const std::string& source, double inset) {
  SheetView v;
  v.source = source;
  v.quad = q;
  const std::vector<cv::Point2f> unit = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<cv::Point2f> dst;
  for (const auto& p : q) dst.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  const cv::Matx33d Hq(cv::getPerspectiveTransform(unit, dst));
  // K^-1 up to the focal length: the columns with the principal point (the image's centre) taken off.
  const double px = 0.5 * (img.width - 1), py = 0.5 * (img.height - 1), diag = std::hypot(img.width, img.height);
  const cv::Vec3d h1(Hq(0, 0), Hq(1, 0), Hq(2, 0)), h2(Hq(0, 1), Hq(1, 1), Hq(2, 1));
  const cv::Vec3d g1(h1[0] - px * h1[2], h1[1] - py * h1[2], h1[2]), g2(h2[0] - px * h2[2], h2[1] - py * h2[2], h2[2]);
  // The sheet's sides are perpendicular: (g1xy . g2xy) / f^2 + g1z g2z = 0.
  const double f2 = -(g1[0] * g2[0] + g1[1] * g2[1]) / (g1[2] * g2[2]);
  double f = kTypicalFocal * diag;
  if (std::isfinite(f2) && f2 > std::pow(0.3 * diag, 2) && f2 < std::pow(4.0 * diag, 2)) {
    f = std::sqrt(f2);
    v.focal_px = f;
  }
  const cv::Vec3d c1(g1[0] / f, g1[1] / f, g1[2]), c2(g2[0] / f, g2[1] / f, g2[2]);
  const double aspect = cv::norm(c1) / cv::norm(c2);  // w / h
  // The sheet's normal, c1 x c2, against the camera's axis.
  const cv::Vec3d normal = c1.cross(c2);
  v.tilt_deg = std::acos(std::min(1.0, std::abs(normal[2]) / cv::norm(normal))) * 180 / std::numbers::pi;
  // As many rectified px as the quad covers in the scan (at most kMaxRectifiedPx), inset cut off.
  std::vector<cv::Point2f> poly(dst.begin(), dst.end());
  const double area = std::min(kMaxRectifiedPx, std::abs(cv::contourArea(poly))) * (1 - 2 * inset) * (1 - 2 * inset);
  const double h = std::sqrt(area / aspect), w = aspect * h;
  v.size = cv::Size(std::max(32, static_cast<int>(std::lround(w))), std::max(32, static_cast<int>(std::lround(h))));
  // Rectified px (u, v), centres at integers, to the unit square with the inset cut off.
  const double sx = (1 - 2 * inset) / v.size.width, sy = (1 - 2 * inset) / v.size.height;
  const cv::Matx33d A(sx, 0, inset + 0.5 * sx, 0, sy, inset + 0.5 * sy, 0, 0, 1);
  v.image_from_sheet = Hq * A;
  return v;
}

// Barely tilted: every corner within half a percent of the diagonal of where a rectangle's would be.
bool barely_tilted(const Quad& q) {
  const double diag = cv::norm(q[2] - q[0]);
  const cv::Point2d c = 0.25 * (q[0] + q[1] + q[2] + q[3]);
  // A parallelogram with right angles: opposite sides equal and the diagonals equal.
  return cv::norm((q[1] - q[0]) - (q[2] - q[3])) < 0.005 * diag && cv::norm((q[3] - q[0]) - (q[2] - q[1])) < 0.005 * diag &&
         std::abs(cv::norm(q[2] - q[0]) - cv::norm(q[3] - q[1])) < 0.005 * diag && cv::norm(c - 0.5 * (q[0] + q[2])) < 0.005 * diag;
}

}  // namespace

std::optional<SheetView> find_sheet(const cv::Mat& rgb8) {
  check_image(rgb8, "image", CV_8UC3);
  const double scale = std::min(1.0, kSmallSide / std::max(rgb8.cols, rgb8.rows));
  cv::Mat small;
  cv::resize(rgb8, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::Mat lum_small = luminance(small), lum8;
  lum_small.convertTo(lum8, CV_8U);
  const double to_scan = static_cast<double>(rgb8.cols) / small.cols;
  const cv::Mat lum = luminance(rgb8);
  const double search = 2.5 * to_scan + 3;
  for (const bool frame : {false, true}) {
    const std::vector<Quad> quads = frame ? frame_quads(lum8, to_scan) : sheet_quads(lum8, to_scan);
    for (const Quad& q : quads) {
      if (!plausible(q, rgb8.size(), frame ? 0.08 : 0.2, 2 * to_scan)) continue;
      const auto refined = refine_quad(lum, q, frame, search);
      if (!refined || !plausible(*refined, rgb8.size(), frame ? 0.08 : 0.2, 1)) continue;
      if (barely_tilted(*refined)) return std::nullopt;
      return view_of(*refined, rgb8.size(), frame ? "drawn frame" : "sheet corners", frame ? 0.015 : 0.01);
    }
  }
  return std::nullopt;
}

cv::Mat rectified_sheet(const cv::Mat& rgb8, const SheetView& v) {
  check_image(rgb8, "image", CV_8UC3);
  cv::Mat out;
  cv::warpPerspective(rgb8, out, cv::Mat(v.image_from_sheet), v.size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace ss::calib
