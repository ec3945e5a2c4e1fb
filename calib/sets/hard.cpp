#include "hard.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/rng.hpp"

namespace ss::calib::sets {

namespace {

constexpr double kPi = std::numbers::pi;

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
double smoothstep(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3 - 2 * t);
}
cv::Vec3d mix(const cv::Vec3d& a, const cv::Vec3d& b, double t) { return a * (1 - t) + b * t; }

// A number in [0, 1) from a few integers: the per-stroke and per-dot randomness that must not
// depend on the order the pixels are visited in.
double hash01(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull ^ (c + 17) * 0x94D049BB133111EBull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

cv::Vec3d random_colour(Rng& rng, double lightness, double saturation) {
  const double h = rng.uniform(0, 2 * kPi);
  const cv::Vec3d c(std::cos(h), std::cos(h - 2.094), std::cos(h + 2.094));
  return cv::Vec3d(lightness, lightness, lightness) + saturation * c;
}

// The sphere and its surroundings on the sheet (sheet px, y down; the light and the normals with
// y up and z toward the viewer).
struct Scene {
  int W = 0, H = 0;
  cv::Vec3d paper;
  double cx = 0, cy = 0, r = 0;
  cv::Vec3d L;                              // toward the light, unit
  double sh_cx = 0, sh_cy = 0, sh_a = 0, sh_b = 0;  // the cast shadow, an axis-aligned ellipse
  double reflected = 0;                     // reflected light along the dark side's rim, 0..~0.35

  // The disc's coverage of the pixel at (x, y): its exact area along the rim's normal.
  double cover(double x, double y) const { return clamp01(r - std::hypot(x - cx, y - cy) + 0.5); }
  // Darkness 1 - max(0, n.L) at (x, y) inside the disc, lightened by the reflected light near
  // the dark side's rim.
  double darkness(double x, double y) const {
    const double dx = (x - cx) / r, dy = -(y - cy) / r;
    const double q = std::min(1.0, dx * dx + dy * dy);
    const double nz = std::sqrt(1 - q);
    const double lam = std::max(0.0, dx * L[0] + dy * L[1] + nz * L[2]);
    const double d = 1 - lam;
    return d * (1 - reflected * smoothstep(0.8, 1.0, std::sqrt(q)) * smoothstep(0.6, 1.0, d));
  }
  // Signed distance (px, approximately) outside the shadow's ellipse: negative inside.
  double shadow_distance(double x, double y) const {
    const double sx = (x - sh_cx) / sh_a, sy = (y - sh_cy) / sh_b;
    return (std::sqrt(sx * sx + sy * sy) - 1.0) * sh_b;
  }
};

// A light from the upper half (azimuth in degrees from +x toward +y up), at elevation giving z.
cv::Vec3d light(double azimuth_deg, double z) {
  const double a = azimuth_deg * kPi / 180, s = std::sqrt(1 - z * z);
  return {s * std::cos(a), s * std::sin(a), z};
}

// Sheet paper with grain, CV_32FC3.
cv::Mat paper_sheet(const Scene& s, Rng& rng) {
  cv::Mat sheet(s.H, s.W, CV_32FC3);
  for (int y = 0; y < s.H; ++y) {
    for (int x = 0; x < s.W; ++x) sheet.at<cv::Vec3f>(y, x) = cv::Vec3f(s.paper * (1.0 + 0.03 * (rng.uniform() - 0.5)));
  }
  return sheet;
}

// Paper tooth: a smoothed noise field of mean 1 that graphite follows (it sits on the grain's peaks).
cv::Mat tooth(int W, int H, Rng& rng, double sigma, double amount) {
  cv::Mat n(H, W, CV_32F);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) n.at<float>(y, x) = static_cast<float>(rng.uniform() - 0.5);
  }
  cv::GaussianBlur(n, n, cv::Size(0, 0), sigma);
  cv::Scalar mean, sd;
  cv::meanStdDev(n, mean, sd);
  n = (n - mean[0]) * (amount / std::max(1e-6, sd[0])) + 1.0;
  cv::max(n, 0.0, n);
  return n;
}

// Pixel bounds of a disc of radius `reach` around (x, y), clipped to the sheet.
cv::Rect bounds(const Scene& s, double x, double y, double reach) {
  const int x0 = std::max(0, static_cast<int>(std::floor(x - reach))), y0 = std::max(0, static_cast<int>(std::floor(y - reach)));
  const int x1 = std::min(s.W - 1, static_cast<int>(std::ceil(x + reach))), y1 = std::min(s.H - 1, static_cast<int>(std::ceil(y + reach)));
  return {x0, y0, std::max(0, x1 - x0 + 1), std::max(0, y1 - y0 + 1)};
}
cv::Rect shadow_bounds(const Scene& s) {
  const int x0 = std::max(0, static_cast<int>(s.sh_cx - s.sh_a - 12)), x1 = std::min(s.W - 1, static_cast<int>(s.sh_cx + s.sh_a + 12));
  const int y0 = std::max(0, static_cast<int>(s.sh_cy - s.sh_b - 12)), y1 = std::min(s.H - 1, static_cast<int>(s.sh_cy + s.sh_b + 12));
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

// Pencil hatching: families of parallel strokes, each family drawn where the darkness passes its
// threshold; every stroke has its own threshold, pressure and wobble, so the strokes stop short
// of the rim raggedly, stroke by stroke, and taper out where they stop.
struct HatchFamily {
  double angle = 0, period = 4, width = 1.2, threshold = 0.4;
};
double hatch_ink(const std::vector<HatchFamily>& fams, std::uint64_t seed, double x, double y, double d) {
  double ink = 0;
  for (std::size_t f = 0; f < fams.size(); ++f) {
    const HatchFamily& h = fams[f];
    const double c = std::cos(h.angle), s = std::sin(h.angle);
    const double v = -x * s + y * c;  // along the stroke
    double u = x * c + y * s;
    const double k = std::floor(u / h.period + 0.5);
    const auto ki = static_cast<std::uint64_t>(static_cast<std::int64_t>(k) + (1 << 20));
    u += 0.35 * std::sin(v / (18 + 10 * hash01(seed, f, ki)) + 6.3 * hash01(seed, f + 7, ki));
    const double dist = std::abs(u - k * h.period);
    const double profile = clamp01(0.5 * h.width - dist + 0.5);
    if (profile <= 0) continue;
    const double thr = h.threshold + 0.12 * (hash01(seed, f + 11, ki) - 0.5);
    const double on = smoothstep(thr, thr + 0.06, d);
    const double pressure = (0.55 + 0.4 * hash01(seed, f + 13, ki)) * (0.8 + 0.2 * std::sin(v / 23 + 3 * hash01(seed, f + 17, ki)));
    ink = 1 - (1 - ink) * (1 - profile * on * pressure);
  }
  return ink;
}

// Each style returns its marks' amount (0 none .. 1 full) at a darkness: where it is ~0 just inside
// the rim, the rim is implied only.
using Amount = std::function<double(double)>;

Amount draw_hatch_short(cv::Mat& sheet, const Scene& s, Rng& rng, std::uint64_t seed) {
  const cv::Vec3d graphite(rng.uniform(55, 85), rng.uniform(55, 85), rng.uniform(60, 95));
  const double a0 = rng.uniform(0, kPi), period = rng.uniform(3.5, 6.0), width = rng.uniform(0.9, 1.7);
  const double t0 = rng.uniform(0.3, 0.5);
  const std::vector<HatchFamily> sphere = {{a0, period, width, t0},
                                           {a0 + rng.uniform(0.8, 1.4), period * rng.uniform(0.9, 1.2), width, t0 + rng.uniform(0.2, 0.3)},
                                           {a0 - rng.uniform(0.35, 0.6), period * rng.uniform(0.9, 1.2), width, t0 + rng.uniform(0.4, 0.5)}};
  // The shadow: its own, flatter strokes, denser toward its middle.
  const double sa = rng.uniform(-0.35, 0.35);
  const std::vector<HatchFamily> shadow = {{sa, period * rng.uniform(0.7, 1.0), width, 0.2},
                                           {sa + rng.uniform(0.5, 0.9), period * rng.uniform(0.8, 1.1), width, 0.55}};
  const double sh_dark = rng.uniform(0.6, 0.95);
  const cv::Rect sb = shadow_bounds(s);
  for (int y = sb.y; y < sb.y + sb.height; ++y) {
    for (int x = sb.x; x < sb.x + sb.width; ++x) {
      const double sd = s.shadow_distance(x, y);
      if (sd > 10) continue;
      const double dark = sh_dark * (1 - smoothstep(-0.35 * s.sh_b, 4.0, sd)) + 0.2 * (1 - smoothstep(-6, 0, sd));
      const double ink = 0.85 * hatch_ink(shadow, seed + 1, x, y, dark) * (1 - s.cover(x, y));
      cv::Vec3f& p = sheet.at<cv::Vec3f>(y, x);
      p = cv::Vec3f(mix(cv::Vec3d(p), graphite, ink));
    }
  }
  const cv::Rect b = bounds(s, s.cx, s.cy, s.r + 1);
  for (int y = b.y; y < b.y + b.height; ++y) {
    for (int x = b.x; x < b.x + b.width; ++x) {
      const double cov = s.cover(x, y);
      if (cov <= 0) continue;
      const double ink = 0.85 * hatch_ink(sphere, seed, x, y, s.darkness(x, y)) * cov;
      cv::Vec3f& p = sheet.at<cv::Vec3f>(y, x);
      p = cv::Vec3f(mix(cv::Vec3d(p), graphite, ink));
    }
  }
  return [t0](double d) { return smoothstep(t0 - 0.06, t0 + 0.06, d); };
}

// Stipple: round ink dots placed at random with a density that follows the darkness (none on the
// lit side past a threshold), each clipped by the rim; the shadow stippled densely around it.
Amount draw_stipple(cv::Mat& sheet, const Scene& s, Rng& rng) {
  const cv::Vec3d ink = rng.uniform() < 0.5 ? cv::Vec3d(rng.uniform(10, 35), rng.uniform(10, 35), rng.uniform(15, 40))
                                            : random_colour(rng, rng.uniform(35, 70), rng.uniform(15, 35));
  const double rho_lo = rng.uniform(0.7, 1.0), rho_hi = rho_lo + rng.uniform(0.3, 0.8);
  const double mean_area = kPi * std::pow(0.5 * (rho_lo + rho_hi), 2);
  const double max_cover = rng.uniform(0.45, 0.7), t0 = rng.uniform(0.1, 0.3), gamma = rng.uniform(1.0, 1.8);
  const double density = max_cover / mean_area;  // dots per px at full darkness
  cv::Mat alpha = cv::Mat::zeros(s.H, s.W, CV_32F);
  auto dot = [&](double x, double y, double rho, bool sphere) {
    const cv::Rect b = bounds(s, x, y, rho + 1);
    for (int py = b.y; py < b.y + b.height; ++py) {
      for (int px = b.x; px < b.x + b.width; ++px) {
        double a = clamp01(rho - std::hypot(px - x, py - y) + 0.5);
        if (a <= 0) continue;
        const double cov = s.cover(px, py);
        a *= sphere ? cov : 1 - cov;
        float& v = alpha.at<float>(py, px);
        v = std::max(v, static_cast<float>(a));
      }
    }
  };
  const double sh_density = rng.uniform(0.3, 0.7);
  const cv::Rect sb = shadow_bounds(s);
  const auto n_shadow = static_cast<long>(density * sb.area());
  for (long k = 0; k < n_shadow; ++k) {
    const double x = sb.x + rng.uniform() * sb.width, y = sb.y + rng.uniform() * sb.height, rho = rng.uniform(rho_lo, rho_hi);
    const double sd = s.shadow_distance(x, y);
    const double p = sh_density * (1 - smoothstep(-0.4 * s.sh_b, 3.0, sd));
    if (rng.uniform() < p && s.cover(x, y) < 1) dot(x, y, rho, false);
  }
  const cv::Rect b = bounds(s, s.cx, s.cy, s.r + 2);
  const auto n_sphere = static_cast<long>(density * b.area());
  for (long k = 0; k < n_sphere; ++k) {
    const double x = b.x + rng.uniform() * b.width, y = b.y + rng.uniform() * b.height, rho = rng.uniform(rho_lo, rho_hi);
    if (std::hypot(x - s.cx, y - s.cy) > s.r + rho) continue;
    const double g = std::pow(smoothstep(t0, 1.0, s.darkness(x, y)), gamma);
    if (rng.uniform() < g) dot(x, y, rho, true);
  }
  for (int y = 0; y < s.H; ++y) {
    for (int x = 0; x < s.W; ++x) {
      const float a = alpha.at<float>(y, x);
      if (a > 0) sheet.at<cv::Vec3f>(y, x) = cv::Vec3f(mix(cv::Vec3d(sheet.at<cv::Vec3f>(y, x)), ink, 0.95 * a));
    }
  }
  return [t0, gamma](double d) { return std::pow(smoothstep(t0, 1.0, d), gamma); };
}

// Faint pencil: a continuous graphite tone (on the paper's tooth, with soft strokes in it) that
// fades into the paper well before the lit side's rim; its edge a little soft.
Amount draw_faint_pencil(cv::Mat& sheet, const Scene& s, Rng& rng) {
  const double tmax = rng.uniform(20, 45), t0 = rng.uniform(0.15, 0.35), gamma = rng.uniform(0.8, 1.5);
  const double edge = rng.uniform(1.0, 2.5);  // the width of the soft edge, px (its middle on the rim)
  const double stroke_angle = rng.uniform(0, kPi), stroke_period = rng.uniform(3, 5), stroke_amount = rng.uniform(0.1, 0.35);
  const cv::Mat grain = tooth(s.W, s.H, rng, rng.uniform(0.7, 1.3), rng.uniform(0.2, 0.35));
  const double sh_tone = tmax * rng.uniform(1.1, 1.6), sh_soft = rng.uniform(3, 8);
  const cv::Vec3d tint(1, 1, 0.93);
  auto soft_cover = [&](double x, double y) { return clamp01((s.r - std::hypot(x - s.cx, y - s.cy)) / edge + 0.5); };
  const cv::Rect sb = shadow_bounds(s);
  for (int y = sb.y; y < sb.y + sb.height; ++y) {
    for (int x = sb.x; x < sb.x + sb.width; ++x) {
      const double t = sh_tone * (1 - smoothstep(-sh_soft, sh_soft, s.shadow_distance(x, y))) * (1 - soft_cover(x, y));
      if (t <= 0) continue;
      cv::Vec3f& p = sheet.at<cv::Vec3f>(y, x);
      p = cv::Vec3f(cv::Vec3d(p) - t * grain.at<float>(y, x) * tint);
    }
  }
  const double c = std::cos(stroke_angle), sn = std::sin(stroke_angle);
  const cv::Rect b = bounds(s, s.cx, s.cy, s.r + edge + 1);
  for (int y = b.y; y < b.y + b.height; ++y) {
    for (int x = b.x; x < b.x + b.width; ++x) {
      const double cov = soft_cover(x, y);
      if (cov <= 0) continue;
      const double strokes = 1 + stroke_amount * std::cos(2 * kPi * (x * c + y * sn) / stroke_period);
      const double t = tmax * std::pow(smoothstep(t0, 1.0, s.darkness(x, y)), gamma) * strokes * cov;
      cv::Vec3f& p = sheet.at<cv::Vec3f>(y, x);
      p = cv::Vec3f(cv::Vec3d(p) - t * grain.at<float>(y, x) * tint);
    }
  }
  return [t0, gamma](double d) { return std::pow(smoothstep(t0, 1.0, d), gamma); };
}

// A painted sphere on a table: a backdrop above the table's far edge (drawn up to the rim on both
// sides), a dark, crisp cast shadow overlapping the sphere's foot, and the sphere's lit side fading
// toward the paper (in half the cases exactly into it).
Amount draw_table_fade(cv::Mat& sheet, const Scene& s, Rng& rng) {
  const double horizon = s.cy - s.r * rng.uniform(-0.2, 0.6);
  const cv::Vec3d backdrop = mix(s.paper * rng.uniform(0.8, 0.93), random_colour(rng, 170, 25), rng.uniform(0, 0.3));
  const double table_k = rng.uniform(0.96, 1.0);
  const double sh_dark = rng.uniform(0.4, 0.75);
  const cv::Vec3d pigment = random_colour(rng, rng.uniform(60, 130), rng.uniform(35, 75));
  const cv::Vec3d fade_to = rng.uniform() < 0.5 ? s.paper : mix(s.paper, pigment, rng.uniform(0.1, 0.25));
  const double t0 = rng.uniform(0.15, 0.4), gamma = rng.uniform(0.8, 1.4);
  for (int y = 0; y < s.H; ++y) {
    for (int x = 0; x < s.W; ++x) {
      cv::Vec3f& p = sheet.at<cv::Vec3f>(y, x);
      cv::Vec3d c(p);
      if (y < horizon) {
        for (int k = 0; k < 3; ++k) c[k] *= backdrop[k] / s.paper[k];  // the grain kept
      } else {
        c *= table_k;
      }
      const double sd = s.shadow_distance(x, y);
      c *= 1 - sh_dark * (1 - smoothstep(-1.2, 1.2, sd));
      const double cov = s.cover(x, y);
      if (cov > 0) {
        const double g = std::pow(smoothstep(t0, 1.0, s.darkness(x, y)), gamma);
        c = mix(c, mix(fade_to, pigment * 0.45, g) * (1 + 0.04 * (rng.uniform() - 0.5)), cov);
      }
      p = cv::Vec3f(c);
    }
  }
  // The table's far edge, drawn up to the rim on both sides.
  const cv::Vec3d line = s.paper * rng.uniform(0.45, 0.7);
  const double dy = horizon - s.cy;
  if (std::abs(dy) < s.r) {
    const double half = std::sqrt(s.r * s.r - dy * dy);
    const cv::Scalar lc(line[0], line[1], line[2]);
    const int yl = static_cast<int>(std::lround(horizon));
    cv::line(sheet, cv::Point(0, yl), cv::Point(static_cast<int>(s.cx - half - 1.5), yl), lc, 1, cv::LINE_AA);
    cv::line(sheet, cv::Point(static_cast<int>(s.cx + half + 1.5), yl), cv::Point(s.W - 1, yl), lc, 1, cv::LINE_AA);
  }
  const double step = cv::norm(fade_to - pigment * 0.45);
  const double left = cv::norm(fade_to - s.paper);  // a fade that stops short of the paper leaves this step
  return [t0, gamma, step, left](double d) { return std::max(std::pow(smoothstep(t0, 1.0, d), gamma), left / step); };
}

// Pencil marks and small colour swatches on the sheet, away from the sphere and its shadow.
void draw_clutter(cv::Mat& sheet, const Scene& s, Rng& rng) {
  auto away = [&](double x, double y) {
    return std::hypot(x - s.cx, y - s.cy) > 1.3 * s.r + 6 && s.shadow_distance(x, y) > 10;
  };
  const cv::Vec3d pencil(rng.uniform(60, 100), rng.uniform(60, 100), rng.uniform(65, 105));
  const int marks = 2 + static_cast<int>(rng.below(3));
  for (int k = 0; k < marks; ++k) {
    const double x0 = rng.uniform(0, s.W), y0 = rng.uniform(0, s.H), ang = rng.uniform(0, kPi), len = rng.uniform(0.05, 0.2) * s.W;
    const double x1 = x0 + len * std::cos(ang), y1 = y0 + len * std::sin(ang);
    bool ok = true;
    for (double t = 0; t <= 1.0; t += 0.1) ok = ok && away(x0 + t * (x1 - x0), y0 + t * (y1 - y0));
    if (!ok) continue;
    cv::line(sheet, cv::Point(int(x0), int(y0)), cv::Point(int(x1), int(y1)), cv::Scalar(pencil[0], pencil[1], pencil[2]), 1,
             cv::LINE_AA);
  }
  const int swatches = static_cast<int>(rng.below(3));
  for (int k = 0; k < swatches; ++k) {
    const double w = rng.uniform(0.04, 0.08) * s.W, h = rng.uniform(0.03, 0.06) * s.H;
    const double x0 = rng.uniform(0, s.W - w), y0 = rng.uniform(0, s.H - h);
    bool ok = true;
    for (double fx : {0.0, 0.5, 1.0}) {
      for (double fy : {0.0, 0.5, 1.0}) ok = ok && away(x0 + fx * w, y0 + fy * h);
    }
    if (!ok) continue;
    const cv::Vec3d col = random_colour(rng, rng.uniform(90, 180), rng.uniform(40, 80));
    cv::rectangle(sheet, cv::Rect(int(x0), int(y0), int(w), int(h)), cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
  }
}

// A frame drawn on the sheet: the outline of an axis-aligned rectangle, its line `width` px wide
// and centred on the rectangle, antialiased by its exact distance.
void draw_frame(cv::Mat& sheet, const cv::Rect2d& f, double width, const cv::Vec3d& ink) {
  const double hx = 0.5 * f.width, hy = 0.5 * f.height, mx = f.x + hx, my = f.y + hy;
  for (int y = std::max(0, int(f.y - width - 2)); y < std::min(sheet.rows, int(f.y + f.height + width + 3)); ++y) {
    for (int x = std::max(0, int(f.x - width - 2)); x < std::min(sheet.cols, int(f.x + f.width + width + 3)); ++x) {
      const double qx = std::abs(x - mx) - hx, qy = std::abs(y - my) - hy;
      const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)), inside = std::min(std::max(qx, qy), 0.0);
      const double a = clamp01(0.5 * width - std::abs(outside + inside) + 0.5);
      if (a <= 0) continue;
      cv::Vec3f& p = sheet.at<cv::Vec3f>(y, x);
      p = cv::Vec3f(mix(cv::Vec3d(p), ink, 0.9 * a));
    }
  }
}

// Uneven light over an image (a gradient and a vignette), as the existing set has.
void uneven_light(cv::Mat& img, Rng& rng) {
  const double gx = rng.uniform(-0.2, 0.2), gy = rng.uniform(-0.2, 0.2), vig = rng.uniform(0.1, 0.35);
  const double px = rng.uniform(0.2, 0.8), py = rng.uniform(0.2, 0.8);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const double u = double(x) / img.cols - px, v = double(y) / img.rows - py;
      img.at<cv::Vec3f>(y, x) *= static_cast<float>(std::clamp(1.0 + gx * u + gy * v - vig * (u * u + v * v), 0.4, 1.2));
    }
  }
}

cv::Point2d apply(const cv::Matx33d& H, cv::Point2d p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

// Rotation by `angle` about the unit `axis` (Rodrigues' formula).
cv::Matx33d rotation(cv::Vec3d axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), x = axis[0], y = axis[1], z = axis[2];
  const cv::Matx33d K(0, -z, y, z, 0, -x, -y, x, 0);
  return cv::Matx33d::eye() * c + (1 - c) * cv::Matx33d(x * x, x * y, x * z, y * x, y * y, y * z, z * x, z * y, z * z) + s * K;
}

// A pinhole camera (focal length f px, principal point at the image's centre, square pixels) seeing
// the sheet turned by R about its point `pivot`, that point at T in the camera's frame: sheet px ->
// image px.
cv::Matx33d camera_homography(double f, cv::Size image, const cv::Matx33d& R, const cv::Vec3d& T, cv::Point2d pivot) {
  const cv::Matx33d K(f, 0, 0.5 * (image.width - 1), 0, f, 0.5 * (image.height - 1), 0, 0, 1);
  const cv::Vec3d t = T - R * cv::Vec3d(pivot.x, pivot.y, 0);
  const cv::Matx33d M(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
  return K * M;
}

// The camera's distance and offset that bring `target` (sheet px) into the image with `margin` px
// to spare on its tighter side, its bounding box's centre shifted by `shift` px from the image's.
cv::Matx33d place_camera(double f, cv::Size image, const cv::Matx33d& R, cv::Point2d pivot,
                         const std::vector<cv::Point2d>& target, double margin, cv::Point2d shift) {
  cv::Vec3d T(0, 0, 2 * f);
  cv::Matx33d H;
  for (int it = 0; it < 12; ++it) {
    H = camera_homography(f, image, R, T, pivot);
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (const auto& p : target) {
      const cv::Point2d q = apply(H, p);
      x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    const double k = std::max((x1 - x0) / (image.width - 1 - 2 * margin), (y1 - y0) / (image.height - 1 - 2 * margin));
    const cv::Point2d want(0.5 * (image.width - 1) + shift.x, 0.5 * (image.height - 1) + shift.y);
    T[0] += (want.x - 0.5 * (x0 + x1)) * T[2] / f;
    T[1] += (want.y - 0.5 * (y0 + y1)) * T[2] / f;
    T[2] *= k;
  }
  return camera_homography(f, image, R, T, pivot);
}

// A table under the sheet: wood or a grey top with soft grain, at the given size.
cv::Mat table_image(cv::Size size, Rng& rng) {
  const cv::Vec3d base = rng.uniform() < 0.6 ? cv::Vec3d(rng.uniform(90, 150), rng.uniform(60, 105), rng.uniform(35, 75))
                                             : cv::Vec3d::all(rng.uniform(55, 115));
  const double beta = rng.uniform(0, kPi), period = rng.uniform(20, 60), wob = rng.uniform(10, 40);
  cv::Mat t(size, CV_32FC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double u = x * std::cos(beta) + y * std::sin(beta), v = -x * std::sin(beta) + y * std::cos(beta);
      const double k = 1 + 0.07 * std::sin(2 * kPi * u / period + 2 * std::sin(v / wob)) + 0.02 * (rng.uniform() - 0.5);
      t.at<cv::Vec3f>(y, x) = cv::Vec3f(base * k);
    }
  }
  return t;
}

}  // namespace

SynthCase make_hard_case(std::uint64_t seed, const HardOptions& opt) {
  Rng rng = Rng::derived(0x4a2d5, seed);
  SynthCase out;
  out.style = static_cast<Style>(static_cast<int>(Style::HatchShort) + static_cast<int>(seed % 4));
  constexpr Mount kMounts[3] = {Mount::Scan, Mount::PhotoCorners, Mount::PhotoFrame};
  out.mount = kMounts[(seed / 4) % 3];
  const int W = opt.width, H = opt.height;

  // The sheet and the sphere on it.
  Scene s;
  s.paper = rng.uniform() < 0.3 ? cv::Vec3d(rng.uniform(175, 200), rng.uniform(150, 170), rng.uniform(115, 135))
                                : cv::Vec3d(rng.uniform(225, 245), rng.uniform(220, 240), rng.uniform(205, 235));
  const double aspect = rng.uniform(1.29, 1.45);
  cv::Rect2d frame;
  if (out.mount == Mount::Scan) {
    s.W = W, s.H = H;
    s.r = rng.uniform(0.2, 0.3) * std::min(W, H);
    s.cx = rng.uniform(0.4, 0.6) * W, s.cy = rng.uniform(0.38, 0.55) * H;
  } else if (out.mount == Mount::PhotoCorners) {
    s.W = 800, s.H = static_cast<int>(std::lround(800 / aspect));
    s.r = rng.uniform(0.2, 0.28) * s.H;
    s.cx = rng.uniform(0.4, 0.6) * s.W, s.cy = rng.uniform(0.4, 0.55) * s.H;
  } else {
    s.r = rng.uniform(110, 150);
  }
  const bool upper_left = out.style == Style::FaintPencil;
  const double lz = out.style == Style::Stipple ? rng.uniform(0.3, 0.7) : rng.uniform(0.2, 0.65);
  s.L = light(upper_left ? rng.uniform(110, 160) : rng.uniform(20, 160), lz);
  s.reflected = out.style == Style::TableFade ? 0.0 : rng.uniform(0, 0.35);
  const double sh_dx = rng.uniform(0.2, 0.8) * s.r * (s.L[0] > 0 ? -1 : 1);
  s.sh_a = rng.uniform(0.9, 1.3) * s.r, s.sh_b = rng.uniform(0.25, 0.4) * s.r;
  const double overlap = out.style == Style::TableFade ? rng.uniform(0.5, 0.9) : rng.uniform(0.4, 0.6);
  if (out.mount == Mount::PhotoFrame) {
    // The frame around the sphere and its shadow; the sheet well beyond it.
    const double half_w = std::max(rng.uniform(1.9, 2.3) * s.r, std::abs(sh_dx) + s.sh_a + 0.3 * s.r);
    const double top = rng.uniform(1.35, 1.6) * s.r, bottom = s.r + (1.0 - overlap) * s.sh_b + s.sh_b + rng.uniform(0.3, 0.5) * s.r;
    const double fx = rng.uniform(-0.1, 0.1) * s.r;
    s.W = static_cast<int>(2 * half_w * rng.uniform(1.9, 2.3)), s.H = static_cast<int>((top + bottom) * rng.uniform(1.9, 2.3));
    s.cx = 0.5 * s.W + fx + rng.uniform(-0.05, 0.05) * s.W, s.cy = 0.5 * s.H - 0.5 * (bottom - top);
    frame = cv::Rect2d(s.cx - fx - half_w, s.cy - top, 2 * half_w, top + bottom);
  }
  s.sh_cx = s.cx + sh_dx, s.sh_cy = s.cy + s.r - overlap * s.sh_b;

  cv::Mat sheet = paper_sheet(s, rng);
  draw_clutter(sheet, s, rng);
  Amount amount;
  switch (out.style) {
    case Style::HatchShort: amount = draw_hatch_short(sheet, s, rng, seed); break;
    case Style::Stipple: amount = draw_stipple(sheet, s, rng); break;
    case Style::FaintPencil: amount = draw_faint_pencil(sheet, s, rng); break;
    default: amount = draw_table_fade(sheet, s, rng); break;
  }
  // How much of the rim is implied only (no marks just inside it), and how much a shadow borders.
  int implied = 0, shadowed = 0;
  for (int k = 0; k < 360; ++k) {
    const double phi = k * kPi / 180, c = std::cos(phi), sn = std::sin(phi);
    implied += amount(s.darkness(s.cx + 0.97 * s.r * c, s.cy + 0.97 * s.r * sn)) < 0.05;
    shadowed += s.shadow_distance(s.cx + 1.03 * s.r * c, s.cy + 1.03 * s.r * sn) < 0;
  }
  out.implied_rim = implied / 360.0;
  out.shadowed_rim = shadowed / 360.0;
  if (out.mount == Mount::PhotoFrame) {
    const cv::Vec3d ink = rng.uniform() < 0.5 ? cv::Vec3d::all(rng.uniform(20, 60)) : s.paper * rng.uniform(0.35, 0.6);
    draw_frame(sheet, frame, rng.uniform(1.5, 3.0), ink);
  }
  out.sheet_rim = Ellipse::circle(s.cx, s.cy, s.r);
  out.sheet_size = cv::Size(s.W, s.H);

  cv::Mat img;
  if (out.mount == Mount::Scan) {
    uneven_light(sheet, rng);
    img = sheet;
  } else {
    // The camera: tilted about an axis in the sheet's plane, rolled a little, the sheet's corners or
    // the frame filling most of the image.
    const double f = rng.uniform(0.75, 1.3) * std::hypot(W, H);
    out.tilt_deg = rng.uniform(10, opt.max_tilt_deg);
    const double axis = rng.uniform(0, kPi), roll = rng.uniform(-0.2, 0.2);
    const cv::Matx33d R = rotation({std::cos(axis), std::sin(axis), 0}, out.tilt_deg * kPi / 180) * rotation({0, 0, 1}, roll);
    const std::vector<cv::Point2d> corners =
        out.mount == Mount::PhotoCorners
            ? std::vector<cv::Point2d>{{-0.5, -0.5}, {s.W - 0.5, -0.5}, {s.W - 0.5, s.H - 0.5}, {-0.5, s.H - 0.5}}
            : std::vector<cv::Point2d>{frame.tl(), {frame.x + frame.width, frame.y}, frame.br(), {frame.x, frame.y + frame.height}};
    const double margin = rng.uniform(0.03, 0.1) * W;
    const cv::Point2d shift(rng.uniform(-0.3, 0.3) * margin, rng.uniform(-0.3, 0.3) * margin);
    out.homography = place_camera(f, cv::Size(W, H), R, {0.5 * s.W, 0.5 * s.H}, corners, margin, shift);
    for (const auto& p : corners) out.quad.push_back(apply(out.homography, p));
    // Supersampled twice: warp at twice the size, then area-average back.
    const cv::Matx33d S(2, 0, 0.5, 0, 2, 0.5, 0, 0, 1);
    const cv::Size big(2 * W, 2 * H);
    cv::Mat warped, mask;
    cv::warpPerspective(sheet, warped, cv::Mat(S * out.homography), big, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::warpPerspective(cv::Mat(sheet.size(), CV_32F, cv::Scalar(1)), mask, cv::Mat(S * out.homography), big, cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::Mat scene = table_image(big, rng);
    for (int y = 0; y < big.height; ++y) {
      for (int x = 0; x < big.width; ++x) {
        const float m = mask.at<float>(y, x);
        scene.at<cv::Vec3f>(y, x) = scene.at<cv::Vec3f>(y, x) * (1 - m) + warped.at<cv::Vec3f>(y, x);
      }
    }
    cv::resize(scene, img, cv::Size(W, H), 0, 0, cv::INTER_AREA);
    cv::GaussianBlur(img, img, cv::Size(0, 0), rng.uniform(0.3, 0.8));
    uneven_light(img, rng);
  }
  out.truth = out.sheet_rim.transformed(out.homography).normalised();

  out.rgb = as_scanned(img, rng, opt.jpeg, out.jpeg_quality);
  return out;
}

}  // namespace ss::calib::sets
