#include "ss/synth/synth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "fixtures.hpp"
#include "paper_reference.hpp"
#include "ss/core/bilinear.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"

namespace ss::synth {
namespace {

using testing::atlas_from;
using testing::ellipsoid;
using testing::random_atlas;
using testing::random_shape;
using testing::reference_synthesize;
using testing::silhouette_start;

TEST(Synth, FastMatcherEqualsBruteForceReferencePixelForPixel) {
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const StyleAtlas A = random_atlas(seed, 12, 4, seed % 2 ? 256 : 3);  // 3 levels: many ties
    const GBuffer gb = random_shape(seed + 100, 34, 28);
    for (int variant = 0; variant < 6; ++variant) {
      Options o = preset("paper");
      o.band = 4;
      o.window = std::array{5, 3, 1, 5, 7, 5}[variant];
      o.patch = std::array{5, 3, 5, 1, 5, 7}[variant];
      o.weighting = variant == 1 ? Weighting::Uniform : Weighting::Gaussian;
      o.feature = variant == 3 || variant == 4 ? Feature::Rgb : Feature::Luminance;
      o.silhouette = variant != 2;
      o.sigma = variant == 4 ? 2.5 : 1.0;
      o.passes = variant == 5 ? 2 : 1;
      o.inset = variant == 5 ? 0.9 : 0.97;
      const Result res = synthesize(A, gb, o);
      const testing::ReferenceResult ref = reference_synthesize(A, gb, o);
      ASSERT_EQ(cv::norm(res.rgb, ref.rgb, cv::NORM_INF), 0.0) << "seed " << seed << " variant " << variant;
      ASSERT_EQ(cv::norm(res.source, ref.source, cv::NORM_INF), 0.0) << "seed " << seed << " variant " << variant;
      ++cases;
    }
  }
  EXPECT_EQ(cases, 36);
}

// The luminance matcher picks AVX2 at run time when the CPU has it; SS_SYNTH_SIMD=scalar forces the
// portable lane code. Both must give the brute-force reference's bytes (above: the default path).
TEST(Synth, PortableFallbackEqualsBruteForceReferenceToo) {
  ASSERT_EQ(setenv("SS_SYNTH_SIMD", "scalar", 1), 0);
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const StyleAtlas A = random_atlas(seed, 12, 4, seed % 2 ? 256 : 3);
    const GBuffer gb = random_shape(seed + 200, 30, 26);
    for (int window : {1, 3, 5, 7}) {
      Options o = preset("paper");
      o.band = 4;
      o.window = window;
      o.patch = window == 3 ? 7 : 5;
      const cv::Mat fallback = synthesize(A, gb, o).rgb;
      EXPECT_EQ(cv::norm(fallback, reference_synthesize(A, gb, o).rgb, cv::NORM_INF), 0.0) << seed << " " << window;
      ++cases;
    }
  }
  ASSERT_EQ(unsetenv("SS_SYNTH_SIMD"), 0);
  EXPECT_EQ(cases, 16);
}

TEST(Synth, OneByOneWindowWithoutSilhouetteIsNearestPixelLitSphere) {
  const StyleAtlas A = random_atlas(7, 20, 6, 256);
  const GBuffer gb = random_shape(8, 60, 50);
  Options o = preset("paper");
  o.window = 1;
  o.silhouette = false;
  const Result res = synthesize(A, gb, o);
  int mismatches = 0, object = 0;
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x) {
      const cv::Vec3b got = res.rgb.at<cv::Vec3b>(y, x);
      if (!gb.mask.at<uchar>(y, x)) {
        mismatches += got != A.background;
        continue;
      }
      ++object;
      const cv::Point2d p = A.normal_to_pixel(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), o.inset);
      mismatches += got != A.rgb.at<cv::Vec3b>(int(std::lround(p.y)), int(std::lround(p.x)));
    }
  EXPECT_GT(object, 500);
  EXPECT_EQ(mismatches, 0);
}

TEST(Synth, EveryDrawnPixelIsAnExactCopyOfTheAtlasPixelInTheSourceMap) {
  const StyleAtlas A = random_atlas(9, 24, 12, 256);
  const GBuffer gb = random_shape(10, 80, 64);
  for (Feature f : {Feature::Luminance, Feature::Rgb}) {
    Options o = preset("paper");
    o.band = gb.band;
    o.feature = f;
    const Result res = synthesize(A, gb, o);
    std::int64_t drawn = 0, bad = 0, band = 0;
    for (int y = 0; y < gb.mask.rows; ++y)
      for (int x = 0; x < gb.mask.cols; ++x) {
        const bool in_object = gb.mask.at<uchar>(y, x) != 0, in_band = gb.in_band(x, y);
        const cv::Vec2i s = res.source.at<cv::Vec2i>(y, x);
        EXPECT_EQ(res.coverage.at<uchar>(y, x) != 0, in_object || in_band);
        if (!in_object && !in_band) {
          bad += s[0] != -1 || res.rgb.at<cv::Vec3b>(y, x) != A.background;
          continue;
        }
        ++drawn;
        band += in_band;
        bad += s[0] < 0 || s[1] < 0 || s[0] >= A.rgb.cols || s[1] >= A.rgb.rows ||
               res.rgb.at<cv::Vec3b>(y, x) != A.rgb.at<cv::Vec3b>(s[1], s[0]);
      }
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(drawn, res.object_pixels + res.band_pixels);
    EXPECT_EQ(band, res.band_pixels);
    EXPECT_GT(res.band_pixels, 100);
  }
}

TEST(Synth, SameSeedSameBytesAtAnyThreadCount) {
  const StyleAtlas A = random_atlas(11, 30, 12, 256);
  const GBuffer gb = random_shape(12, 120, 90);
  for (Order order : {Order::Scanline, Order::Random, Order::Interval}) {
    for (Init init : {Init::Envmap, Init::Noise}) {
      Options o = preset("paper");
      o.order = order;
      o.init = init;
      o.seed = 42;
      o.passes = 2;
      o.threads = 1;
      const Result one = synthesize(A, gb, o);
      for (int t : {2, 3, 8, 0}) {
        o.threads = t;
        const Result many = synthesize(A, gb, o);
        EXPECT_EQ(cv::norm(one.rgb, many.rgb, cv::NORM_INF), 0.0) << to_string(order) << " threads " << t;
        EXPECT_EQ(cv::norm(one.source, many.source, cv::NORM_INF), 0.0);
      }
    }
  }
}

TEST(Synth, EveryFlagThatChangesTheMethodChangesTheOutput) {
  const StyleAtlas A = random_atlas(13, 30, 14, 256);
  const GBuffer gb = random_shape(14, 100, 80);
  const Options base = preset("paper");
  const cv::Mat ref = synthesize(A, gb, base).rgb;
  auto differs = [&](auto&& tweak) {
    Options o = base;
    tweak(o);
    return cv::norm(ref, synthesize(A, gb, o).rgb, cv::NORM_L1) > 0;
  };
  EXPECT_TRUE(differs([](Options& o) { o.init = Init::Noise; }));
  EXPECT_TRUE(differs([](Options& o) { o.search = Search::Envmap; }));
  EXPECT_TRUE(differs([](Options& o) { o.window = 3; }));
  EXPECT_TRUE(differs([](Options& o) { o.patch = 3; }));
  EXPECT_TRUE(differs([](Options& o) { o.weighting = Weighting::Uniform; }));
  EXPECT_TRUE(differs([](Options& o) { o.sigma = 3.0; }));
  EXPECT_TRUE(differs([](Options& o) { o.feature = Feature::Rgb; }));
  EXPECT_TRUE(differs([](Options& o) { o.order = Order::Random; }));
  EXPECT_TRUE(differs([](Options& o) { o.order = Order::Interval; }));
  EXPECT_TRUE(differs([](Options& o) { o.order = Order::Interval; o.interval = 2; }) );
  EXPECT_TRUE(differs([](Options& o) { o.passes = 2; }));
  EXPECT_TRUE(differs([](Options& o) { o.silhouette = false; }));
  EXPECT_TRUE(differs([](Options& o) { o.band = 5; }));
  EXPECT_TRUE(differs([](Options& o) { o.inset = 0.9; }));
  // The seed matters where randomness is used, and only there.
  Options r = base;
  r.order = Order::Random;
  r.seed = 1;
  const cv::Mat r1 = synthesize(A, gb, r).rgb;
  r.seed = 2;
  EXPECT_GT(cv::norm(r1, synthesize(A, gb, r).rgb, cv::NORM_L1), 0);
  Options s = base;
  s.seed = 99;
  EXPECT_EQ(cv::norm(ref, synthesize(A, gb, s).rgb, cv::NORM_INF), 0);
}

TEST(Synth, EnvmapSearchIsTheLitSphereImage) {
  const StyleAtlas A = random_atlas(15, 20, 8, 256);
  const GBuffer gb = random_shape(16, 60, 50);
  Options o = preset("paper");
  o.search = Search::Envmap;
  const Result res = synthesize(A, gb, o);
  EXPECT_EQ(cv::norm(res.rgb, lit_sphere(A, gb, o.inset, A.background), cv::NORM_INF), 0);
  EXPECT_EQ(res.band_pixels, 0);
}

// Without Result::initial the output is the same bytes and the field is empty; with it (the
// default) the initial image is the lit sphere on the object, the atlas at each band pixel's
// silhouette start on the band and the paper elsewhere, in the coherent search (which draws the lit
// sphere after the output's start) as in the targeted one.
TEST(Synth, InitialImageOnlyWhenAsked) {
  const StyleAtlas A = random_atlas(19, 30, 12, 256);
  const GBuffer gb = random_shape(20, 90, 70);
  std::vector<std::pair<const char*, Options>> cases;
  for (int threads : {1, 2}) {
    Options coherent;
    coherent.threads = threads;
    cases.emplace_back("coherent", coherent);
  }
  Options paper = preset("paper");
  cases.emplace_back("paper", paper);
  paper.search = Search::Envmap;
  cases.emplace_back("envmap search", paper);
  paper = preset("paper");
  paper.init = Init::Noise;
  paper.seed = 5;
  cases.emplace_back("noise init", paper);
  const cv::Mat lit = lit_sphere(A, gb, Options{}.inset, A.background);
  for (auto& [name, o] : cases) {
    o.band = gb.band;  // the G-buffer's band, as the reference reads it
    const Result kept = synthesize(A, gb, o), without = synthesize(A, gb, o, {.initial = false});
    EXPECT_TRUE(without.initial.empty()) << name;
    EXPECT_EQ(cv::norm(kept.rgb, without.rgb, cv::NORM_INF), 0) << name;
    EXPECT_EQ(cv::norm(kept.source, without.source, cv::NORM_INF), 0) << name;
    EXPECT_EQ(cv::norm(kept.coverage, without.coverage, cv::NORM_INF), 0) << name;
    ASSERT_EQ(kept.initial.size(), gb.size()) << name;
    if (o.init == Init::Noise) continue;
    int wrong = 0;
    for (int y = 0; y < gb.mask.rows; ++y) {
      for (int x = 0; x < gb.mask.cols; ++x) {
        const bool object = gb.mask.at<std::uint8_t>(y, x) != 0;
        const bool band = !object && o.search != Search::Envmap && kept.coverage.at<std::uint8_t>(y, x) != 0;
        const cv::Vec3b want = object ? lit.at<cv::Vec3b>(y, x)
                               : band ? sample_bilinear(A.rgb, silhouette_start(A, gb, x, y))
                                      : A.background;
        wrong += kept.initial.at<cv::Vec3b>(y, x) != want;
      }
    }
    EXPECT_EQ(wrong, 0) << name;
  }
}

TEST(Synth, RefusesWhatItCannotDo) {
  const StyleAtlas A = random_atlas(17, 6, 1, 256);  // 15 x 15 atlas
  const GBuffer gb = random_shape(18, 30, 30);
  Options o = preset("paper");
  o.window = 17;
  try {
    synthesize(A, gb, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "window = 17: expected at most the atlas's smaller side, 15 px");
  }
  o = {};
  o.search = Search::FullFlann;
  EXPECT_THROW(synthesize(A, gb, o), std::invalid_argument);
  o = {};
  o.patch = 2;
  EXPECT_THROW(synthesize(A, gb, o), std::invalid_argument);
  GBuffer empty = gb;
  empty.mask.setTo(0);
  EXPECT_THROW(synthesize(A, empty, preset("paper")), std::invalid_argument);
}

TEST(Synth, StopsWhenCancelled) {
  const StyleAtlas A = random_atlas(21, 20, 8, 256);
  const GBuffer gb = random_shape(22, 60, 50);
  for (int threads : {1, 2}) {
    Options o = preset("paper");
    o.threads = threads;
    ss::request_cancel();
    EXPECT_THROW(synthesize(A, gb, o), ss::Cancelled) << threads;
    ss::cancel_flag().store(false);
    EXPECT_NO_THROW(synthesize(A, gb, o));
  }
}

TEST(Synth, SilhouettePassRunsNearestTheEdgeFirst) {
  for (std::uint64_t seed : {19u, 20u, 21u}) {
    const GBuffer gb = random_shape(seed, 40 + static_cast<int>(seed), 40);
    const auto order = band_order(gb);
    ASSERT_FALSE(order.empty());
    // Ties in scan-line order: the stable sort of the band's pixels by their distance.
    std::vector<cv::Point> sorted;
    for (int y = 0; y < gb.mask.rows; ++y) {
      for (int x = 0; x < gb.mask.cols; ++x) {
        if (gb.nearest.at<cv::Vec2i>(y, x)[0] >= 0) sorted.emplace_back(x, y);
      }
    }
    std::stable_sort(sorted.begin(), sorted.end(), [&](const cv::Point& a, const cv::Point& b) {
      return gb.band_distance.at<float>(a) < gb.band_distance.at<float>(b);
    });
    EXPECT_EQ(order, sorted) << seed;
    for (std::size_t i = 1; i < order.size(); ++i) {
      EXPECT_LE(gb.band_distance.at<float>(order[i - 1]), gb.band_distance.at<float>(order[i]));
    }
  }
}

}  // namespace
}  // namespace ss::synth
