// The procedural styles. Every texture is a pure function of the screen position, the keys drawn
// from ss::Rng(seed) and the tone at that position, so the same style drawn on the sphere and on
// any target has the same texture at the same pixel scale.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "noise.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/core/rng.hpp"
#include "ss/procedural/style.hpp"

namespace ss::procedural {

using detail::fbm;
using detail::hash_unit;
using detail::smoothstep;
using detail::value_noise;
using detail::value_noise_1d;

namespace {

// Independent keys for each texture layer, drawn in a fixed order from the style's seed.
struct Keys {
  std::uint64_t grain, hatch[2], stipple[2], blotch, granule, outline;
  explicit Keys(std::uint64_t seed) {
    Rng rng(seed);
    grain = rng.next_u64();
    hatch[0] = rng.next_u64();
    hatch[1] = rng.next_u64();
    stipple[0] = rng.next_u64();
    stipple[1] = rng.next_u64();
    blotch = rng.next_u64();
    granule = rng.next_u64();
    outline = rng.next_u64();
  }
};

// Paper grain in [0, 1), mean about 0.5: a fine tooth slightly stretched along x, over a softer
// mottle. Sizes in px times `scale`.
double paper_grain(const Keys& k, double x, double y, double scale) {
  const double fine = value_noise(k.grain, x / (1.3 * scale), y / (1.0 * scale));
  const double mid = value_noise(k.grain + 1, x / (3.2 * scale), y / (2.6 * scale));
  const double soft = value_noise(k.grain + 2, x / (9.0 * scale), y / (9.0 * scale));
  return 0.5 * fine + 0.3 * mid + 0.2 * soft;
}

cv::Vec3d lerp(const cv::Vec3d& a, const cv::Vec3d& b, double t) { return a + (b - a) * t; }

cv::Vec3b to_rgb8(const cv::Vec3d& c) {
  return {cv::saturate_cast<std::uint8_t>(c[0]), cv::saturate_cast<std::uint8_t>(c[1]),
          cv::saturate_cast<std::uint8_t>(c[2])};
}

// Darkening of parallel strokes at pixel (x, y): the product of (1 - stroke coverage) of the
// strokes near it, for one layer at `angle_deg`; `darkness_gate` maps darkness to the share of
// strokes drawn.
double hatch_layer(const StyleOptions& o, std::uint64_t key, double angle_deg, double x, double y,
                   double darkness, double grain) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  // Stroke direction on screen (counter-clockwise from x with y up) in image coordinates.
  const double dx = std::cos(a), dy = -std::sin(a);
  const double u = -dy * x + dx * y;  // across the strokes
  const double v = dx * x + dy * y;   // along the strokes
  const double sp = o.hatch_spacing * o.scale;
  const double len = o.hatch_length * o.scale;
  const double width = o.hatch_width * o.scale;
  const double jitter = o.hatch_jitter * o.scale;
  const auto k0 = static_cast<std::int64_t>(std::floor(u / sp));
  double white = 1.0;
  for (std::int64_t k = k0 - 1; k <= k0 + 1; ++k) {
    const double phase = hash_unit(key, k, 0, 1) * len;
    const double sv = (v + phase) / len;
    const double fj = std::floor(sv);
    const auto j = static_cast<std::int64_t>(fj);
    const double f = sv - fj;  // position along this stroke, 0..1
    const double thr = hash_unit(key, k, j, 2);
    // Strokes are drawn where the darkness exceeds their threshold: density follows tone.
    const double active = smoothstep(0.02 + 0.85 * thr, 0.08 + 0.85 * thr, darkness);
    if (active <= 0.0) continue;
    const double start = 0.08 * hash_unit(key, k, j, 3), end = 1.0 - 0.08 * hash_unit(key, k, j, 4);
    const double taper = smoothstep(start, start + 0.06, f) * (1.0 - smoothstep(end - 0.06, end, f));
    if (taper <= 0.0) continue;
    const double centre = (static_cast<double>(k) + 0.5) * sp +
                          0.2 * sp * (hash_unit(key, k, j, 5) - 0.5) +                 // offset per stroke
                          2.0 * jitter * (hash_unit(key, k, j, 6) - 0.5) * (f - 0.5) +  // slight slant
                          jitter * (2.0 * value_noise_1d(key, k, v / (0.6 * len)) - 1.0);  // wobble
    const double dist = (u - centre) / width;
    const double profile = std::exp(-dist * dist);
    // Lighter pressure in the lights, as a hand does.
    const double pressure = (0.7 + 0.3 * hash_unit(key, k, j, 8)) * (0.5 + 0.5 * smoothstep(0.0, 0.6, darkness));
    const double c = std::clamp(profile * taper * pressure * active * (0.45 + 1.1 * grain), 0.0, 1.0);
    white *= 1.0 - 0.92 * c;
  }
  return white;
}

// Stipple: (1 - coverage) of the dots around (x, y). Dot decisions use the tone at the dot centre,
// so dots are whole; a dot whose centre is outside the object is not drawn.
double stipple_white(const StyleOptions& o, const Keys& keys, const cv::Mat& dark, const cv::Mat& mask,
                     double x, double y) {
  const double cell = o.stipple_cell * o.scale;
  double white = 1.0;
  for (int layer = 0; layer < 2; ++layer) {
    const std::uint64_t key = keys.stipple[layer];
    const double off = 0.5 * cell * layer;
    const auto ci = static_cast<std::int64_t>(std::floor((x - off) / cell));
    const auto cj = static_cast<std::int64_t>(std::floor((y - off) / cell));
    for (std::int64_t j = cj - 1; j <= cj + 1; ++j) {
      for (std::int64_t i = ci - 1; i <= ci + 1; ++i) {
        const double px = (static_cast<double>(i) + 0.1 + 0.8 * hash_unit(key, i, j, 1)) * cell + off;
        const double py = (static_cast<double>(j) + 0.1 + 0.8 * hash_unit(key, i, j, 2)) * cell + off;
        const int qx = static_cast<int>(std::lround(px)), qy = static_cast<int>(std::lround(py));
        if (qx < 0 || qy < 0 || qx >= mask.cols || qy >= mask.rows || !mask.at<std::uint8_t>(qy, qx)) continue;
        // The second layer only fills in the darks.
        const double thr = layer == 0 ? 0.03 + 0.8 * hash_unit(key, i, j, 3) : 0.45 + 0.5 * hash_unit(key, i, j, 3);
        if (dark.at<float>(qy, qx) <= thr) continue;
        const double r = o.dot_radius * o.scale * (0.7 + 0.6 * hash_unit(key, i, j, 4));
        const double d = std::hypot(x - px, y - py);
        const double c = std::clamp(r + 0.5 - d, 0.0, 1.0);
        white *= 1.0 - c;
      }
    }
  }
  return white;
}

// Watercolour pigment density at an object pixel (transmittance = (ink/255)^density). The layer
// borders are made sharp in *pixels* (their width in tone units is the tone's gradient times a
// fixed pixel width), so that a wash keeps its edge character on any target size.
double wash_density(const StyleOptions& o, const Keys& keys, const cv::Mat& dark, const cv::Mat& mask,
                    int x, int y, double inside_px, double grain) {
  const double s = o.scale;
  const auto effective = [&](int px, int py) {
    px = std::clamp(px, 0, dark.cols - 1);
    py = std::clamp(py, 0, dark.rows - 1);
    if (!mask.at<std::uint8_t>(py, px)) px = x, py = y;
    return dark.at<float>(py, px) + 0.22 * (fbm(keys.blotch, px, py, 48.0 * s, 3) - 0.5);
  };
  const double darkness = dark.at<float>(y, x);
  const double d = effective(x, y);
  const double gx = 0.5 * (effective(x + 1, y) - effective(x - 1, y));
  const double gy = 0.5 * (effective(x, y + 1) - effective(x, y - 1));
  const double grad = std::max(1e-4, std::hypot(gx, gy));  // tone units per px
  const double blotch = fbm(keys.blotch, x, y, 48.0 * s, 3);
  double density = 0.12 + 0.3 * darkness;
  // Layered washes: each later layer covers the darker part; its border is about 1.5 px soft and
  // the pigment pools in a darker line about 4 px wide just inside it.
  for (const double level : {0.30, 0.62}) {
    const double cover = smoothstep(level - 0.75 * s * grad, level + 0.75 * s * grad, d);
    const double pooled = cover * std::exp(-std::max(0.0, d - level) / (4.0 * s * grad));
    density += 0.22 * cover + 0.18 * pooled;
  }
  density *= 0.8 + 0.4 * blotch;
  if (o.wash_edge_px > 0) density *= 1.0 + 0.7 * std::exp(-(inside_px - 1.0) / (o.wash_edge_px * s));
  const double granule = value_noise(keys.granule, x / (2.2 * s), y / (2.2 * s));
  density *= 1.0 + o.granulation * (0.45 * (granule - 0.5) + 0.25 * (grain - 0.5));
  return std::max(0.0, density);
}

}  // namespace

cv::Mat tone(const GBuffer& gb, const StyleOptions& o) {
  o.check();
  check_image(gb.mask, "gbuffer.mask", CV_8UC1);
  check_image(gb.normals, "gbuffer.normals", CV_32FC3);
  check_arg(gb.normals.size() == gb.mask.size(), "gbuffer.normals size", gb.normals.size(), "the mask's size");
  const cv::Vec3d l = o.light / cv::norm(o.light);
  cv::Mat t(gb.mask.size(), CV_32FC1, cv::Scalar(1.0));
  for (int y = 0; y < t.rows; ++y) {
    const auto* m = gb.mask.ptr<std::uint8_t>(y);
    const auto* n = gb.normals.ptr<cv::Vec3f>(y);
    auto* out = t.ptr<float>(y);
    for (int x = 0; x < t.cols; ++x) {
      if (!m[x]) continue;
      double lit = std::max(0.0, n[x][0] * l[0] + n[x][1] * l[1] + n[x][2] * l[2]);
      if (o.shading == Shading::Toon) {
        const int b = std::min(o.toon_levels - 1, static_cast<int>(lit * o.toon_levels));
        lit = static_cast<double>(b) / (o.toon_levels - 1);
      }
      out[x] = static_cast<float>(o.ambient + (1.0 - o.ambient) * lit);
    }
  }
  return t;
}

cv::Mat draw(const GBuffer& gb, const StyleOptions& o) {
  const cv::Mat t = tone(gb, o);  // checks o and the G-buffer's planes
  if (o.has_outline()) {
    check_arg(!gb.nearest.empty() && !gb.band_distance.empty(), "gbuffer.band", "not computed",
              "a silhouette band (compute_silhouette_band) for the outline");
    check_arg(gb.band >= std::ceil(o.outline_px + 2.0), "gbuffer.band", gb.band,
              "at least outline_px + 2 px for the outline");
  }
  const Keys keys(o.seed);
  const cv::Mat dark = 1.0 - t;
  cv::Mat inside;
  if (o.kind == StyleKind::Watercolor) cv::distanceTransform(gb.mask, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Vec3d paper(o.paper[0], o.paper[1], o.paper[2]);
  const cv::Vec3d ink(o.ink[0], o.ink[1], o.ink[2]);
  const bool grainy_paper = o.kind != StyleKind::Stipple;
  cv::Vec3d absorb;  // watercolour: per-channel log transmittance at density 1
  for (int c = 0; c < 3; ++c) absorb[c] = std::log(std::max(1.0, ink[c]) / 255.0);

  cv::Mat out(gb.mask.size(), CV_8UC3);
  for (int y = 0; y < out.rows; ++y) {
    const auto* m = gb.mask.ptr<std::uint8_t>(y);
    const auto* dk = dark.ptr<float>(y);
    auto* row = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x) {
      const double g = paper_grain(keys, x, y, o.scale);
      const double gs = o.grain_strength;
      cv::Vec3d paper_here = grainy_paper ? paper * (1.0 + gs * 0.09 * (g - 0.5)) : paper;
      if (o.kind == StyleKind::Watercolor) paper_here = paper * (1.0 + gs * 0.12 * (g - 0.5));
      cv::Vec3d c = paper_here;
      if (m[x]) {
        const double d = dk[x];
        switch (o.kind) {
          case StyleKind::Grain:
          case StyleKind::Outlined: {
            const double cover = std::clamp(d * (1.0 + gs * 1.4 * (g - 0.5)), 0.0, 1.0);
            c = lerp(paper_here, ink, cover);
            break;
          }
          case StyleKind::Hatching: {
            const double ge = 0.5 + gs * (g - 0.5);
            double white = hatch_layer(o, keys.hatch[0], o.hatch_angle, x, y, d, ge);
            if (o.cross_hatch && d > o.cross_threshold) {
              const double dc = (d - o.cross_threshold) / std::max(1e-6, 1.0 - o.cross_threshold);
              white *= hatch_layer(o, keys.hatch[1], o.hatch_angle + 90.0, x, y, dc, ge);
            }
            // A light graphite smudge under the strokes, caught by the paper's tooth.
            white *= 1.0 - std::clamp(0.18 * d * (0.4 + 1.2 * ge), 0.0, 1.0);
            c = lerp(paper_here, ink, 1.0 - white);
            break;
          }
          case StyleKind::Stipple:
            c = lerp(paper_here, ink, 1.0 - stipple_white(o, keys, dark, gb.mask, x, y));
            break;
          case StyleKind::Watercolor: {
            const double density = wash_density(o, keys, dark, gb.mask, x, y, inside.at<float>(y, x), g);
            for (int ch = 0; ch < 3; ++ch) c[ch] = paper_here[ch] * std::exp(absorb[ch] * density);
            break;
          }
        }
      } else if (o.has_outline() && gb.nearest.at<cv::Vec2i>(y, x)[0] >= 0) {
        // Ink just outside the silhouette, its width wandering a little along the contour.
        const double bd = gb.band_distance.at<float>(y, x);
        const double w = o.outline_px * (0.8 + 0.4 * value_noise(keys.outline, x / 23.0, y / 23.0));
        const double cover = std::clamp(w + 0.5 - bd, 0.0, 1.0) * std::clamp(0.88 + 0.3 * (g - 0.5), 0.0, 1.0);
        c = lerp(paper_here, ink, cover);
      }
      row[x] = to_rgb8(c);
    }
  }
  return out;
}

}  // namespace ss::procedural
