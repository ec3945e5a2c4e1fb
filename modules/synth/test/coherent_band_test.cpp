// The default mode's silhouette pass (with the band guide) against a plain reference written here
// from the definition at the top of coherent.cpp: after each object sweep the band is drawn as the
// targeted search draws it (complete neighbourhood over the current output, the window around the
// silhouette start, the start first and replaced only by a strictly smaller score), every
// candidate's sum taken in the 8 lanes of N(k), plus float(band_guide) * (B_a(k) - b_q)^2, B_a by a
// search over every disc pixel. Object pixels are not compared with band pixels, so the object
// sweeps are synthesize()'s with the silhouette off (coherent_test.cpp holds them to their own
// reference), and the band starts from the initial image's band (the atlas at each start, as the
// targeted search's reference in synth_test.cpp holds it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "simd_paths.hpp"
#include "ss/core/image.hpp"
#include "ss/core/rng.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

using testing::atlas_from;
using testing::ellipsoid;
using testing::silhouette_start;
using testing::ScopedEnv;

struct Drawn {
  cv::Mat rgb, source;
};

// B_a: 0 on the disc (hypot <= radius), else float(sqrt) of the least squared distance to a disc
// pixel, or reach + 1 beyond reach.
cv::Mat outside_disc(const StyleAtlas& A, int reach) {
  const int W = A.rgb.cols, H = A.rgb.rows;
  auto disc = [&](int x, int y) { return std::hypot(x - A.center.x, y - A.center.y) <= A.radius; };
  std::vector<cv::Point> pixels;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      if (disc(u, v)) pixels.emplace_back(u, v);
  cv::Mat b(H, W, CV_32F);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      int e = std::numeric_limits<int>::max();
      for (const cv::Point& p : pixels) e = std::min(e, (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y));
      b.at<float>(y, x) = disc(x, y)        ? 0.f
                          : e <= reach * reach ? static_cast<float>(std::sqrt(static_cast<double>(e)))
                                               : static_cast<float>(reach + 1);
    }
  }
  return b;
}

// synthesize() with the silhouette pass drawn by the reference: `objects[p]` is the output after
// object sweep p, `initial` the initial image (its band: the atlas at each start).
Drawn reference(const StyleAtlas& A, GBuffer gb, const Options& o, const std::vector<Drawn>& objects, const cv::Mat& initial) {
  compute_silhouette_band(gb, o.band);
  const int P = o.patch / 2, wh = o.window / 2, W = gb.mask.cols, H = gb.mask.rows;
  const float paper = luminance(A.background);
  std::vector<cv::Point> band;  // increasing distance from the object, ties in scan-line order
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (gb.in_band(x, y)) band.emplace_back(x, y);
  std::stable_sort(band.begin(), band.end(), [&](cv::Point a, cv::Point b) {
    return gb.band_distance.at<float>(a) < gb.band_distance.at<float>(b);
  });
  const cv::Mat B = outside_disc(A, o.band + static_cast<int>(std::ceil(std::sqrt(2.0) * wh)) + 3);
  auto ya = [&](int x, int y) {
    return x < 0 || y < 0 || x >= A.rgb.cols || y >= A.rgb.rows ? paper : luminance(A.rgb.at<cv::Vec3b>(y, x));
  };
  Drawn d{objects[0].rgb.clone(), objects[0].source.clone()};
  for (const cv::Point& q : band) d.rgb.at<cv::Vec3b>(q) = initial.at<cv::Vec3b>(q);
  for (int pass = 0; pass < o.passes; ++pass) {
    for (int y = 0; y < H; ++y)  // the object as object sweep `pass` left it
      for (int x = 0; x < W; ++x)
        if (gb.mask.at<uchar>(y, x)) {
          d.rgb.at<cv::Vec3b>(y, x) = objects[pass].rgb.at<cv::Vec3b>(y, x);
          d.source.at<cv::Vec2i>(y, x) = objects[pass].source.at<cv::Vec2i>(y, x);
        }
    for (const cv::Point& q : band) {
      auto yo = [&](int x, int y) { return x < 0 || y < 0 || x >= W || y >= H ? paper : luminance(d.rgb.at<cv::Vec3b>(y, x)); };
      const cv::Point2d s = silhouette_start(A, gb, q.x, q.y);
      const cv::Point c(std::clamp<int>(int(std::lround(s.x)), wh, A.rgb.cols - 1 - wh),
                        std::clamp<int>(int(std::lround(s.y)), wh, A.rgb.rows - 1 - wh));
      std::vector<cv::Point> cands{c};
      for (int dy = -wh; dy <= wh; ++dy)
        for (int dx = -wh; dx <= wh; ++dx)
          if (dx != 0 || dy != 0) cands.push_back(c + cv::Point(dx, dy));
      float best = 0;
      cv::Point b;
      for (std::size_t j = 0; j < cands.size(); ++j) {
        const cv::Point k = cands[j];
        float acc[8] = {};  // lane l of chunk j holds dx = 8 j + l - P; rows top to bottom
        for (int dy = -P; dy <= P; ++dy) {
          for (int dx = -P; dx <= P; ++dx) {
            const float w = o.weighting == Weighting::Uniform
                                ? 1.f
                                : static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma)));
            const float e = ya(k.x + dx, k.y + dy) - yo(q.x + dx, q.y + dy);
            float& a = acc[(dx + P) % 8];
            a = a + w * (e * e);
          }
        }
        float score = ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
        if (o.band_guide > 0) {
          const float e = B.at<float>(k) - gb.band_distance.at<float>(q);
          score += static_cast<float>(o.band_guide) * (e * e);
        }
        if (j == 0 || score < best) {
          best = score;
          b = k;
        }
      }
      d.rgb.at<cv::Vec3b>(q) = A.rgb.at<cv::Vec3b>(b);
      d.source.at<cv::Vec2i>(q) = {b.x, b.y};
    }
  }
  return d;
}

// A noisy shaded atlas whose margin (12 px) is noisy too, so that band candidates rarely tie.
StyleAtlas noisy_atlas(std::uint64_t seed, int margin = 12) {
  Rng rng(seed);
  return atlas_from(20, margin, {235, 230, 220}, [&](int, int, cv::Vec3d n, bool inside) {
    const double base = inside ? 40 + 180 * std::max(0.0, n.dot(cv::Vec3d(-0.3, 0.5, 0.81))) : 200;
    const auto v = static_cast<uchar>(std::clamp(base + rng.uniform(-40, 40), 0.0, 255.0));
    return cv::Vec3b(v, static_cast<uchar>(v * 0.9), static_cast<uchar>(255 - v / 2));
  });
}

// The ellipsoid (its band cut by the image's border), one cut by the image's left and bottom
// edges, and one with a hole and a slit (band pixels inside the object's outline).
GBuffer target(int kind) {
  if (kind == 1) return ellipsoid(30, 26, 2.0, 24.5, 17.5, 14.0, 12.0);
  GBuffer gb = ellipsoid(42, 36, 20.5, 17.0, 17.5, 14.0, 12.0);
  if (kind == 2) {
    for (int y = 12; y <= 15; ++y)
      for (int x = 18; x <= 21; ++x) gb.mask.at<uchar>(y, x) = 0;
    for (int y = 20; y <= 30; ++y) gb.mask.at<uchar>(y, 26) = 0;
    compute_silhouette_band(gb, gb.band);
  }
  return gb;
}

// The silhouette pass of synthesize() on `simd`, and the reference from its object sweeps.
struct Both {
  Result lib;
  Drawn ref;
};
Both run(const char* simd, const Options& o, std::uint64_t seed, int kind) {
  const StyleAtlas A = noisy_atlas(seed);
  const GBuffer gb = target(kind);
  ScopedEnv env("SS_SYNTH_SIMD", simd);
  Both r;
  r.lib = synthesize(A, gb, o);
  std::vector<Drawn> objects;
  for (int p = 1; p <= o.passes; ++p) {
    Options off = o;
    off.silhouette = false;
    off.passes = p;
    const Result obj = synthesize(A, gb, off);
    objects.push_back({obj.rgb, obj.source});
  }
  r.ref = reference(A, gb, o, objects, r.lib.initial);
  // Band pixels are not compared: the object is the same with the pass as without it.
  const cv::Mat& last = objects.back().rgb;
  cv::Mat a, b;
  r.lib.rgb.copyTo(a, gb.mask);
  last.copyTo(b, gb.mask);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "the silhouette pass changed the object";
  return r;
}

// Pixels whose sources differ.
int differing_sources(const cv::Mat& a, const cv::Mat& b) {
  int n = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) n += a.at<cv::Vec2i>(y, x) != b.at<cv::Vec2i>(y, x);
  return n;
}

void expect_same(const char* simd, const Options& o, std::uint64_t seed, const std::string& what, int kind = 0) {
  const Both r = run(simd, o, seed, kind);
  EXPECT_GT(r.lib.band_pixels, 100) << what;
  EXPECT_EQ(differing_sources(r.lib.source, r.ref.source), 0) << what << " on " << simd;
  EXPECT_EQ(cv::norm(r.lib.rgb, r.ref.rgb, cv::NORM_INF), 0.0) << what << " on " << simd;
}

// Once per lane-sum path (Paths/CoherentBand.*/avx2, scalar); one this CPU cannot run is skipped by name.
class CoherentBand : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { SS_SKIP_UNLESS_THE_CPU_RUNS(GetParam()); }
};

TEST_P(CoherentBand, DefaultMatchesTheDefinition) {
  for (std::uint64_t seed : {1u, 2u, 3u}) expect_same(GetParam(), Options{}, seed, "default seed " + std::to_string(seed));
}

TEST_P(CoherentBand, EveryTermMatchesTheDefinition) {
  Options o;
  o.band_guide = 0;  // the paper's pass
  expect_same(GetParam(), o, 4, "band guide off");
  o = Options{};
  o.band_guide = 1000;  // a guide the patch sums (~1e4) can outweigh
  expect_same(GetParam(), o, 5, "band guide 1000");
  o = Options{};
  o.passes = 2;  // the band drawn after each sweep, the second over the first's band
  expect_same(GetParam(), o, 6, "two passes");
  o.band_guide = 3000;
  expect_same(GetParam(), o, 7, "two passes, band guide 3000");
  for (int patch : {1, 3, 9}) {  // 9: two 8-lane chunks per row
    o = Options{};
    o.patch = patch;
    o.band_guide = 2000;
    expect_same(GetParam(), o, 8, "patch " + std::to_string(patch));
  }
  for (int window : {1, 5}) {  // the guide's reach grows with the window
    o = Options{};
    o.window = window;
    expect_same(GetParam(), o, 9, "window " + std::to_string(window));
  }
  o = Options{};
  o.band = 4;
  o.weighting = Weighting::Uniform;
  o.band_guide = 500;
  expect_same(GetParam(), o, 10, "band 4, uniform weights, guide 500");
}

TEST_P(CoherentBand, TheImageBorderAndHolesMatchTheDefinition) {
  Options o;
  expect_same(GetParam(), o, 11, "object cut by the image", 1);
  expect_same(GetParam(), o, 12, "a hole and a slit", 2);
  o.band_guide = 1000;
  o.passes = 2;
  expect_same(GetParam(), o, 13, "a hole and a slit, guide 1000, two passes", 2);
}

INSTANTIATE_TEST_SUITE_P(Paths, CoherentBand, ::testing::Values("avx512", "avx2", "scalar"),
                         [](const auto& info) { return std::string(info.param); });

TEST(CoherentBandReference, SeesABrokenTerm) {
  // The comparison can fail: the silhouette pass with the guide's weight changed (the object sweeps
  // are the same) disagrees with the reference of the unchanged options on many band pixels.
  for (const double guide : {Options{}.band_guide, 1000.0}) {
    Options o;
    o.band_guide = guide;
    const Both r = run("scalar", o, 14, 0);
    ASSERT_EQ(differing_sources(r.lib.source, r.ref.source), 0);
    for (const double changed : {0.0, guide * 0.25, guide * 4}) {
      o.band_guide = changed;
      EXPECT_GT(differing_sources(synthesize(noisy_atlas(14), target(0), o).source, r.ref.source), 20)
          << "guide " << guide << " -> " << changed;
    }
  }
}

}  // namespace
}  // namespace ss::synth
