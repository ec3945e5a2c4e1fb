// Sub-pixel boundary points: one edge per ray from the model's centre, searched within a window
// around the model's curve in the colour-gradient profile along the ray.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ss/core/image.hpp"

namespace ss::calib::detail {

Ellipse WorkImage::to_scan(const Ellipse& e) const {
  const cv::Point2d c = to_scan(e.center());
  return {c.x, c.y, e.a * factor, e.b * factor, e.angle_deg};
}
Ellipse WorkImage::to_work(const Ellipse& e) const {
  const cv::Point2d c = to_work(e.center());
  return {c.x, c.y, e.a / factor, e.b / factor, e.angle_deg};
}

int fine_factor(double radius) { return std::max(1, static_cast<int>(std::floor(radius / 320.0))); }
int coarse_factor(double radius) { return std::max(fine_factor(radius), static_cast<int>(std::floor(radius / 240.0))); }

WorkImage make_work_image(const cv::Mat& rgb8, cv::Point2d center, double radius, int factor, bool coarse) {
  WorkImage w;
  w.factor = std::max(1, factor);
  const int k = w.factor;
  const double half = 1.5 * radius + 8 * k;
  int x0 = static_cast<int>(std::floor((center.x - half) / k)), y0 = static_cast<int>(std::floor((center.y - half) / k));
  int x1 = static_cast<int>(std::ceil((center.x + half) / k)), y1 = static_cast<int>(std::ceil((center.y + half) / k));
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, rgb8.cols / k);
  y1 = std::min(y1, rgb8.rows / k);
  w.offset = {x0, y0};
  cv::Mat crop = rgb8(cv::Rect(x0 * k, y0 * k, (x1 - x0) * k, (y1 - y0) * k));
  cv::Mat small;
  if (k > 1) {
    cv::resize(crop, small, cv::Size(x1 - x0, y1 - y0), 0, 0, cv::INTER_AREA);
  } else {
    small = crop;
  }
  w.small8 = small;
  if (!coarse) return w;
  // Blurred in 8 bits (OpenCV's fixed-point path, several times faster than in float on a large
  // photo's crop), then floats: the coarse passes only track and score; the points the fits use come
  // from the fine image.
  cv::Mat blurred;
  cv::GaussianBlur(small, blurred, cv::Size(0, 0), std::clamp(radius / k / 60.0, 1.5, 4.0));
  blurred.convertTo(w.coarse, CV_32FC3);
  return w;
}

void make_fine(WorkImage& w) {
  if (!w.rgb.empty()) return;
  w.small8.convertTo(w.rgb, CV_32FC3);
  cv::GaussianBlur(w.rgb, w.rgb, cv::Size(0, 0), 0.8);
}

namespace {

bool sample(const cv::Mat& f, double x, double y, cv::Vec3f& out) {
  if (x < 0 || y < 0 || x > f.cols - 1.001 || y > f.rows - 1.001) return false;
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const float fx = static_cast<float>(x - ix), fy = static_cast<float>(y - iy);
  const cv::Vec3f* r0 = f.ptr<cv::Vec3f>(iy) + ix;
  const cv::Vec3f* r1 = f.ptr<cv::Vec3f>(iy + 1) + ix;
  out = (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
  return true;
}

double parabola(double ym, double y0, double yp) {
  const double den = ym - 2 * y0 + yp;
  if (den >= 0) return 0;
  return std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5);
}

constexpr double kStep = 0.5;        // profile sample spacing, work px
constexpr double kMinStrength = 3;   // weakest edge kept, 0..255 units per px
constexpr double kMaxLineFrac = 0.07; // widest drawn outline, fraction of the radius

struct Found {
  bool ok = false;
  double rho = 0, strength = 0, width = 0;
  int sign = 0;  // luminance going outward: -1 darkens, +1 brightens
  bool outline = false;
};

Found edge_on_ray(const cv::Mat& img, cv::Point2d c, double phi, double rho0_in, double rho1_in, double rho_model) {
  const cv::Point2d u(std::cos(phi), std::sin(phi)), n(-u.y, u.x);
  // The edge is searched in [rho0_in, rho1_in]; the profile reaches a line's width beyond on both
  // sides, so that the other side of a drawn line at the window's end is still seen.
  const double line_max = std::max(4.0, kMaxLineFrac * rho_model);
  const double rho0 = std::max(0.0, rho0_in - line_max), rho1 = rho1_in + line_max;
  const int m = static_cast<int>((rho1 - rho0) / kStep) + 1;
  if (m < 9) return {};
  std::vector<cv::Vec3f> prof;
  prof.reserve(m);
  for (int j = 0; j < m; ++j) {
    const double rho = rho0 + j * kStep;
    cv::Vec3f acc(0, 0, 0), v;
    bool ok = true;
    for (int t = -1; t <= 1 && ok; ++t) {
      const cv::Point2d p = c + rho * u + static_cast<double>(t) * n;
      ok = sample(img, p.x, p.y, v);
      acc += v;
    }
    if (!ok) break;
    prof.push_back(acc * (1.0f / 3));
  }
  const int M = static_cast<int>(prof.size());
  if (M < 9) return {};
  // Smooth with a binomial kernel (sigma 1 sample), then differentiate.
  std::vector<cv::Vec3f> s(M);
  for (int j = 0; j < M; ++j) {
    cv::Vec3f acc(0, 0, 0);
    const float w[5] = {1, 4, 6, 4, 1};
    for (int k = -2; k <= 2; ++k) acc += w[k + 2] * prof[std::clamp(j + k, 0, M - 1)];
    s[j] = acc * (1.0f / 16);
  }
  std::vector<double> D(M, 0.0), dL(M, 0.0), L(M, 0.0);
  for (int j = 0; j < M; ++j) L[j] = ss::luminance(s[j]);
  for (int j = 1; j < M - 1; ++j) {
    const cv::Vec3f d = (s[j + 1] - s[j - 1]) * static_cast<float>(1.0 / (2 * kStep));
    D[j] = std::sqrt(d.dot(d));
    dL[j] = ss::luminance(d);
  }
  int best = -1;
  const int j_lo = std::max(2, static_cast<int>(std::ceil((rho0_in - rho0) / kStep)));
  const int j_hi = std::min(M - 2, static_cast<int>((rho1_in - rho0) / kStep) + 1);
  for (int j = j_lo; j < j_hi; ++j) {
    if (D[j] >= D[j - 1] && D[j] > D[j + 1] && D[j] >= kMinStrength && (best < 0 || D[j] > D[best])) best = j;
  }
  if (best < 0) return {};
  Found f;
  f.ok = true;
  f.strength = D[best];
  f.rho = rho0 + (best + parabola(D[best - 1], D[best], D[best + 1])) * kStep;
  f.sign = dL[best] < 0 ? -1 : 1;
  // A drawn line: a darkening edge and a brightening one close together around a dark valley.
  const int wmax = static_cast<int>(line_max / kStep);
  int partner = -1;
  for (int j = std::max(2, best - wmax); j <= std::min(M - 3, best + wmax); ++j) {
    if (j == best || !(D[j] >= D[j - 1] && D[j] > D[j + 1]) || D[j] < 0.3 * D[best]) continue;
    const bool inner_outer = (f.sign < 0 && j > best && dL[j] > 0) || (f.sign > 0 && j < best && dL[j] < 0);
    if (!inner_outer) continue;
    if (partner < 0 || D[j] > D[partner]) partner = j;
  }
  if (partner >= 0) {
    const int j1 = std::min(best, partner), j2 = std::max(best, partner);
    double lmin = 1e9;
    for (int j = j1; j <= j2; ++j) lmin = std::min(lmin, L[j]);
    const double lin = L[std::max(0, j1 - 4)], lout = L[std::min(M - 1, j2 + 4)];
    if (lmin < std::min(lin, lout) - 10) {
      const double rp = rho0 + (partner + parabola(D[partner - 1], D[partner], D[partner + 1])) * kStep;
      f.width = std::abs(rp - f.rho);
      f.rho = 0.5 * (rp + f.rho);
      f.outline = true;
    }
  }
  return f;
}

}  // namespace

std::vector<RayEdge> gather_edges(const cv::Mat& image, const Ellipse& model, int rays, double window_px) {
  // Each ray reads the image alone, so the rays are shared among the threads (most of a 12 MP
  // photo's calibration is here); `found` is indexed by ray, the same at any thread count.
  std::vector<Found> found(rays);
  cv::parallel_for_(cv::Range(0, rays), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const double phi = 2 * std::numbers::pi * i / rays;
      const double rm = model.radius_along(phi);
      const double r0 = std::max(0.3 * rm, rm - window_px), r1 = rm + window_px;
      found[i] = edge_on_ray(image, model.center(), phi, r0, r1, rm);
    }
  }, 8);
  std::vector<double> widths;
  int n_ok = 0;
  for (const Found& f : found) {
    if (!f.ok) continue;
    ++n_ok;
    if (f.outline) widths.push_back(f.width);
  }
  // Mostly lines: the drawing has an outline, and a lone edge on a ray is one side of that line.
  double half_width = 0;
  const bool outlined = n_ok > 0 && widths.size() * 2 > static_cast<std::size_t>(n_ok);
  if (outlined) {
    std::nth_element(widths.begin(), widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2), widths.end());
    half_width = 0.5 * widths[widths.size() / 2];
  }
  std::vector<RayEdge> out;
  for (int i = 0; i < rays; ++i) {
    const Found& f = found[i];
    if (!f.ok) continue;
    double rho = f.rho;
    if (outlined && !f.outline) rho -= f.sign * half_width;  // brightening outward: the line's outer side
    const double phi = 2 * std::numbers::pi * i / rays;
    out.push_back({model.center() + rho * cv::Point2d(std::cos(phi), std::sin(phi)), f.strength, f.outline || outlined});
  }
  return out;
}

std::vector<cv::Point2d> points_of(const std::vector<RayEdge>& edges) {
  std::vector<cv::Point2d> p;
  p.reserve(edges.size());
  for (const auto& e : edges) p.push_back(e.p);
  return p;
}

}  // namespace ss::calib::detail
