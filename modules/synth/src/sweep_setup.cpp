#include "sweep_setup.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "ss/core/bilinear.hpp"
#include "ss/core/check.hpp"
#include "ss/core/inner_band.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"
#include "ss/core/row_bands.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {

cv::Point2d silhouette_start(const StyleAtlas& atlas, const GBuffer& gb, int x, int y) {
  const cv::Vec2i s = gb.nearest.at<cv::Vec2i>(y, x);
  const cv::Vec3f n = gb.normals.at<cv::Vec3f>(s[1], s[0]);
  double dx = n[0], dy = -n[1];  // screen direction, y down
  double len = std::hypot(dx, dy);
  if (len < 1e-6) {  // a silhouette pixel facing the viewer (one-pixel objects): use the band offset
    dx = x - s[0];
    dy = y - s[1];
    len = std::hypot(dx, dy);
  }
  dx /= len;
  dy /= len;
  const double rr = detail::band_rim_radius(atlas);
  return {atlas.center.x + rr * dx + (x - s[0]), atlas.center.y + rr * dy + (y - s[1])};
}

namespace {

// `points` nearest first by `distance` (CV_32FC1), ties in the given order: std::stable_sort by the
// distance, as one sort of integers (each the distance's bits, ordered as the floats are, above
// the point's place), several times faster than the comparisons through the image.
std::vector<cv::Point> nearest_first(const std::vector<cv::Point>& points, const cv::Mat& distance) {
  check_arg(points.size() <= (std::uint64_t{1} << 32), "band pixels", static_cast<double>(points.size()),
            "at most 2^32 (a key keeps a point's place in 32 bits)");
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float d = distance.at<float>(points[i]);
    std::uint32_t bits = std::bit_cast<std::uint32_t>(d == 0.f ? 0.f : d);  // -0 ties with +0
    bits = (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;               // negatives reversed, below
    keys[i] = static_cast<std::uint64_t>(bits) << 32 | i;
  }
  std::sort(keys.begin(), keys.end());
  std::vector<cv::Point> sorted(points.size());
  for (std::size_t i = 0; i < keys.size(); ++i) sorted[i] = points[keys[i] & 0xffffffffu];
  return sorted;
}

}  // namespace

std::vector<cv::Point> band_order(const GBuffer& gb) {
  std::vector<cv::Point> pts;
  for (int y = 0; y < gb.mask.rows; ++y) {
    const auto* near = gb.nearest.ptr<cv::Vec2i>(y);
    for (int x = 0; x < gb.mask.cols; ++x) {
      if (near[x][0] >= 0) pts.emplace_back(x, y);
    }
  }
  return nearest_first(pts, gb.band_distance);
}

namespace detail {

InnerBandOptions inner_band_options(const Options& o) {
  InnerBandOptions io;
  io.depth_px = o.inner_depth;
  io.crease_deg = o.inner_crease_deg;
  io.band = o.inner_band;
  return io;
}

double patch_weight(const Options& o, int dx, int dy) {
  return o.weighting == Weighting::Uniform ? 1.0 : std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma));
}

namespace {

// Wei and Levoy's start: every pixel to be drawn holds a random atlas pixel.
cv::Mat noise_image(const StyleAtlas& atlas, const GBuffer& gb, const std::vector<cv::Point>& band,
                    std::uint64_t seed) {
  const cv::Vec3b bg = atlas.background;
  cv::Mat img(gb.size(), CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
  Rng rng(seed);
  auto random_pixel = [&] {
    const auto x = static_cast<int>(rng.below(static_cast<std::uint64_t>(atlas.rgb.cols)));
    const auto y = static_cast<int>(rng.below(static_cast<std::uint64_t>(atlas.rgb.rows)));
    return atlas.rgb.at<cv::Vec3b>(y, x);
  };
  for (int y = 0; y < gb.mask.rows; ++y) {
    for (int x = 0; x < gb.mask.cols; ++x) {
      if (gb.mask.at<std::uint8_t>(y, x)) img.at<cv::Vec3b>(y, x) = random_pixel();
    }
  }
  for (const cv::Point& q : band) img.at<cv::Vec3b>(q) = random_pixel();
  return img;
}

}  // namespace

cv::Point2d band_start(const StyleAtlas& atlas, const CleanAngles& clean, const cv::Vec3f& normal, cv::Point s,
                       cv::Point q, bool inner, double* turn) {
  double dx = normal[0], dy = -normal[1];  // screen direction, y down
  double ox = q.x - s.x, oy = q.y - s.y;   // q - s
  double len = std::hypot(dx, dy);
  if (len < 1e-6 || (inner && dx * ox + dy * oy <= 0)) {
    dx = ox;
    dy = oy;
    len = std::hypot(dx, dy);
  }
  dx /= len;
  dy /= len;
  const double angle = std::atan2(-dy, dx) * 180 / std::numbers::pi;  // y up, as the surroundings
  const double read = clean.map(angle);
  if (turn) *turn = 0;
  if (read != angle) {  // turn d and q - s to the clean angle
    const double t = (read - angle) * std::numbers::pi / 180, c = std::cos(t), sn = std::sin(t);
    if (turn) *turn = t;
    const double rx = c * dx + sn * dy, ry = -sn * dx + c * dy;  // counter-clockwise on screen (y down)
    const double px = c * ox + sn * oy, py = -sn * ox + c * oy;
    dx = rx, dy = ry, ox = px, oy = py;
  }
  const double rr = detail::band_rim_radius(atlas);
  return {atlas.center.x + rr * dx + ox, atlas.center.y + rr * dy + oy};
}

SweepSetup set_up_sweep(const StyleAtlas& atlas, const GBuffer& gb_in, const Options& o, bool draw_band, Init init,
                        bool keep_initial, Result& res) {
  SweepSetup s;
  s.input = &gb_in;
  if (draw_band && (gb_in.nearest.empty() || gb_in.band != o.band)) {
    s.recomputed = gb_in;
    compute_silhouette_band(s.recomputed, o.band);
  }
  const GBuffer& gb = s.gb();
  res.object_pixels = cv::countNonZero(gb.mask);
  const CleanAngles clean(atlas.surroundings);
  if (draw_band && !clean.none()) {  // with no clean angle the band is left to the paper
    s.band = band_order(gb);
    for (const cv::Point& q : s.band) s.distances.push_back(gb.band_distance.at<float>(q));
    s.inner_begin = s.band.size();
    if (draws_inner_contours(atlas, o)) {
      const InnerBandOptions io = inner_band_options(o);
      const InnerBand inner = gb.inner && gb.inner->options == io ? *gb.inner : compute_inner_band(gb, io);
      std::vector<cv::Point> pts;
      for (int y = 0; y < gb.mask.rows && !inner.nearest.empty(); ++y) {
        const auto* near = inner.nearest.ptr<cv::Vec2i>(y);
        for (int x = 0; x < gb.mask.cols; ++x) {
          if (near[x][0] >= 0) pts.emplace_back(x, y);  // inner.in_band(x, y)
        }
      }
      for (const cv::Point& q : nearest_first(pts, inner.distance)) {
        const cv::Vec2i e = inner.nearest.at<cv::Vec2i>(q);
        s.band.push_back(q);
        s.distances.push_back(inner.distance.at<float>(q));
        double turn = 0;
        s.starts.push_back(band_start(atlas, clean, gb.normals.at<cv::Vec3f>(e[1], e[0]), {e[0], e[1]}, q, true, &turn));
        s.turns.push_back(turn);
      }
    }
  }
  // The starts of the band outside the object (computed once for every pass), before the inner band's;
  // each its own, so on the call's threads in bands of the order.
  std::vector<cv::Point2d> outer(s.inner_begin);
  std::vector<double> outer_turns(s.inner_begin);
  for_index_bands(static_cast<int>(s.inner_begin), o.threads, [&](int, int first, int end) {
    for (int i = first; i < end; ++i) {
      const cv::Point q = s.band[static_cast<std::size_t>(i)];
      const cv::Vec2i n = gb.nearest.at<cv::Vec2i>(q);
      outer[static_cast<std::size_t>(i)] = band_start(atlas, clean, gb.normals.at<cv::Vec3f>(n[1], n[0]), {n[0], n[1]},
                                                      q, false, &outer_turns[static_cast<std::size_t>(i)]);
    }
  });
  s.starts.insert(s.starts.begin(), outer.begin(), outer.end());
  s.turns.insert(s.turns.begin(), outer_turns.begin(), outer_turns.end());
  // The coherent search reads no object pixel of the initial image (it draws each before any read):
  // the output starts as the paper on the object, and the object's lit sphere goes into the initial
  // image alone, on the call's threads, when the caller keeps it.
  const bool lit_after_copy = init == Init::Envmap && o.search == Search::Coherent;
  cv::Mat start;  // the initial image as the search reads it
  if (lit_after_copy) {
    const cv::Vec3b bg = atlas.background;
    start = cv::Mat(gb.size(), CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
  } else if (init == Init::Envmap) {
    start = lit_sphere(atlas, gb, o.inset, atlas.background, o.threads);
  }
  if (init == Init::Envmap) {
    for (std::size_t i = 0; i < s.band.size(); ++i) {
      start.at<cv::Vec3b>(s.band[i]) = sample_bilinear(atlas.rgb, s.starts[i]);
    }
  } else {
    start = noise_image(atlas, gb, s.band, o.seed);
  }
  res.coverage = gb.mask.clone();
  for (const cv::Point& q : s.band) res.coverage.at<std::uint8_t>(q) = 255;
  res.source = cv::Mat(gb.size(), CV_32SC2, cv::Scalar(-1, -1));
  if (!keep_initial) {
    res.rgb = start;
    return s;
  }
  res.rgb = start.clone();
  if (lit_after_copy) lit_sphere(atlas, gb, o.inset, atlas.background, o.threads).copyTo(start, gb.mask);
  res.initial = start;
  return s;
}

}  // namespace detail
}  // namespace ss::synth
