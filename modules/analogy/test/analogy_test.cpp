#include "ss/analogy/analogy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <flann/flann.hpp>

#include <opencv2/imgproc.hpp>

#include "deterministic_random_device.hpp"
#include "fixtures.hpp"
#include "search.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"

namespace ss::analogy {
namespace {

using testing::drawn_sphere;
using testing::ellipsoid;
using testing::gray_to_rgb8;
using testing::texture;

synth::Options exact_options() {
  synth::Options so;
  so.search = synth::Search::FullExact;
  return so;
}

double psnr8(const cv::Mat& a, const cv::Mat& b) { return cv::PSNR(a, b, 255.0); }

double share_equal_sources(const cv::Mat& s1, const cv::Mat& s2, const cv::Mat& mask) {
  std::int64_t same = 0, n = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<std::uint8_t>(y, x)) continue;
      ++n;
      same += s1.at<cv::Vec2i>(y, x) == s2.at<cv::Vec2i>(y, x);
    }
  return n ? double(same) / double(n) : 0.0;
}

// --- the search itself ---------------------------------------------------------------------

// Clustered data, like image features: 30 centres plus noise; `rows` table rows, `queries` queries.
void clustered(int rows, int queries, int dims, std::vector<float>& table, std::vector<float>& q) {
  Rng rng(7);
  table.assign(std::size_t(rows) * dims, 0.f);
  q.assign(std::size_t(queries) * dims, 0.f);
  std::vector<float> centres(30 * dims);
  for (auto& c : centres) c = float(rng.uniform());
  for (int i = 0; i < rows; ++i)
    for (int d = 0; d < dims; ++d) table[i * dims + d] = centres[(i % 30) * dims + d] + float(0.1 * rng.normal());
  for (int i = 0; i < queries; ++i)
    for (int d = 0; d < dims; ++d) q[i * dims + d] = centres[(i % 30) * dims + d] + float(0.1 * rng.normal());
}

// Nearest row and squared distance for every query, from one search.
std::vector<std::pair<int, float>> answers(const detail::NearestSearch& s, const std::vector<float>& q, int dims) {
  std::vector<std::pair<int, float>> out;
  for (std::size_t k = 0; k * dims < q.size(); ++k) {
    float d = 0;
    const int i = s.nearest(&q[k * dims], d);
    out.emplace_back(i, d);
  }
  return out;
}

int count_differences(const std::vector<std::pair<int, float>>& a, const std::vector<std::pair<int, float>>& b) {
  int n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) n += a[k] != b[k];
  return n;
}

// The stock FLANN KDTreeIndex made repeatable: same seed, same trees (so the same approximate
// answers at few checks, where they depend on the trees); another seed, other trees.
TEST(Search, FlannTreesFollowTheSeed) {
  const int rows = 3000, dims = 40, queries = 300;
  std::vector<float> table, q;
  clustered(rows, queries, dims, table, q);
  const detail::FeatureTable ft{table.data(), rows, dims};
  const auto a = answers(*detail::make_flann_search(ft, 4, 8, 11), q, dims);
  std::srand(12345);  // whatever std::rand() was doing before must not matter
  const auto b = answers(*detail::make_flann_search(ft, 4, 8, 11), q, dims);
  const auto c = answers(*detail::make_flann_search(ft, 4, 8, 12), q, dims);
  EXPECT_EQ(count_differences(a, b), 0);
  const int differ = count_differences(a, c);
  std::printf("seeds 11 and 12 (4 trees, 8 checks): %d of %d answers differ\n", differ, queries);
  EXPECT_GE(differ, queries / 10);
}

// The wrapped std::random_device: inside a scope it is our generator, nested scopes restore the
// outer one, and outside any scope it is the real device again.
TEST(Search, RandomDeviceIsSeededOnlyInsideTheScope) {
  std::vector<unsigned> inner, again;
  {
    const detail::SeededRandomDevice scope(99);
    std::random_device rd;
    Rng ref(99);
    for (int i = 0; i < 4; ++i) {
      inner.push_back(rd());
      EXPECT_EQ(inner.back(), unsigned(ref.next_u64() >> 32));
    }
    {
      const detail::SeededRandomDevice nested(5);
      EXPECT_EQ(rd(), unsigned(Rng(5).next_u64() >> 32));
    }
    EXPECT_EQ(rd(), unsigned(ref.next_u64() >> 32));
  }
  {
    const detail::SeededRandomDevice scope(99);
    std::random_device rd;
    for (int i = 0; i < 4; ++i) again.push_back(rd());
  }
  EXPECT_EQ(inner, again);
  // Outside: 8 draws of the real device, not our sequence (equal by chance with probability 2^-256).
  std::random_device rd;
  std::vector<unsigned> real;
  for (int i = 0; i < 8; ++i) real.push_back(rd());
  Rng ref(99);
  std::vector<unsigned> ours;
  for (int i = 0; i < 8; ++i) ours.push_back(unsigned(ref.next_u64() >> 32));
  EXPECT_NE(real, ours);
}

// The control that makes FlannTreesFollowTheSeed meaningful: the stock index built twice with
// std::rand() seeded alike but without our scope (the real random_device) gives other trees.
TEST(Search, StockFlannWithoutTheScopeIsNotRepeatable) {
  const int rows = 3000, dims = 40, queries = 300;
  std::vector<float> table, q;
  clustered(rows, queries, dims, table, q);
  auto run = [&] {
    flann::Matrix<float> data(table.data(), rows, dims);
    flann::KDTreeIndex<flann::L2<float>> index(data, flann::KDTreeIndexParams(4));
    flann::seed_random(11);
    index.buildIndex();
    flann::SearchParams sp(8);
    sp.cores = 1;
    std::vector<std::pair<int, float>> out;
    for (int k = 0; k < queries; ++k) {
      std::size_t idx = 0;
      float d = 0;
      flann::Matrix<float> query(&q[std::size_t(k) * dims], 1, dims);
      flann::Matrix<std::size_t> indices(&idx, 1, 1);
      flann::Matrix<float> dists(&d, 1, 1);
      index.knnSearch(query, indices, dists, 1, sp);
      out.emplace_back(int(idx), d);
    }
    return out;
  };
  const int differ = count_differences(run(), run());
  std::printf("stock FLANN, same std::rand() seed, real random_device: %d of %d answers differ\n", differ, queries);
  EXPECT_GE(differ, queries / 10);
}


TEST(Search, ExactMatchesAPlainLoopAndFlannMostlyAgrees) {
  const int rows = 3000, dims = 40, queries = 300;
  Rng rng(7);
  std::vector<float> table(std::size_t(rows) * dims), q(std::size_t(queries) * dims);
  // Clustered data, like image features: 30 centres plus noise.
  std::vector<float> centres(30 * dims);
  for (auto& c : centres) c = float(rng.uniform());
  for (int i = 0; i < rows; ++i)
    for (int d = 0; d < dims; ++d) table[i * dims + d] = centres[(i % 30) * dims + d] + float(0.1 * rng.normal());
  for (int i = 0; i < queries; ++i)
    for (int d = 0; d < dims; ++d) q[i * dims + d] = centres[(i % 30) * dims + d] + float(0.1 * rng.normal());
  const detail::FeatureTable ft{table.data(), rows, dims};
  const auto exact = detail::make_exact_search(ft);
  const auto flann = detail::make_flann_search(ft, 4, 256, 1);
  int agree = 0;
  for (int k = 0; k < queries; ++k) {
    const float* qq = &q[std::size_t(k) * dims];
    int best = -1;
    double bd = 1e300;
    for (int i = 0; i < rows; ++i) {  // the plain reference
      double s = 0;
      for (int d = 0; d < dims; ++d) s += double(table[i * dims + d] - qq[d]) * (table[i * dims + d] - qq[d]);
      if (s < bd) bd = s, best = i;
    }
    float de = 0, df = 0;
    ASSERT_EQ(exact->nearest(qq, de), best) << "query " << k;
    EXPECT_NEAR(de, bd, 1e-4 * bd + 1e-6);
    const int f = flann->nearest(qq, df);
    EXPECT_GE(df, de * (1 - 1e-5f));  // an approximate neighbour is never nearer than the nearest
    agree += f == best;
  }
  std::printf("FLANN (4 trees, 256 checks) found the exact neighbour for %d of %d queries\n", agree, queries);
  EXPECT_GE(agree, queries * 7 / 10);
}

// --- the classic filter analogy ----------------------------------------------------------

TEST(FilterAnalogy, BlurOfBIsRecoveredAboveThreshold) {
  const cv::Mat a = texture(64, 64, 1), b = texture(64, 64, 2);
  cv::Mat a_blur, b_blur;
  cv::GaussianBlur(a, a_blur, cv::Size(0, 0), 2.0, 2.0, cv::BORDER_REFLECT);
  cv::GaussianBlur(b, b_blur, cv::Size(0, 0), 2.0, 2.0, cv::BORDER_REFLECT);
  Problem p;
  p.a = a;
  p.a_prime = gray_to_rgb8(a_blur);
  p.b = b;
  p.fill = {128, 128, 128};
  Options ao;
  ao.levels = 2;
  ao.kappa = 0;
  const Output o = image_analogy(p, exact_options(), ao);
  const cv::Mat want = gray_to_rgb8(b_blur);
  const double got = psnr8(o.rgb, want);
  const double identity = psnr8(gray_to_rgb8(b), want);  // doing nothing: B itself
  std::printf("filter analogy PSNR %.2f dB against blur(B); B itself %.2f dB\n", got, identity);
  EXPECT_GT(got, 30.0);            // the stated threshold (measured 32.2 dB)
  EXPECT_GT(got, identity + 4.0);  // and clearly better than not filtering (26.5 dB)
}

// B is A with another brightness and contrast: only with Hertzmann's remapping do the matches
// land on the corresponding pixels of A.
TEST(FilterAnalogy, LuminanceRemappingFindsTheCorrespondingPixels) {
  const cv::Mat a = texture(48, 48, 3);
  cv::Mat b = 0.5 * a + 0.3, a_blur;
  cv::GaussianBlur(a, a_blur, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REFLECT);
  Problem p;
  p.a = a;
  p.a_prime = gray_to_rgb8(a_blur);
  p.b = b;
  Options ao;
  ao.levels = 1;
  ao.kappa = 0;
  const auto identity_share = [&](const Output& o) {
    int n = 0;
    for (int y = 0; y < b.rows; ++y)
      for (int x = 0; x < b.cols; ++x) n += o.source.at<cv::Vec2i>(y, x) == cv::Vec2i(x, y);
    return double(n) / double(b.total());
  };
  const double off = identity_share(image_analogy(p, exact_options(), ao));
  ao.remap_luminance = true;
  const double on = identity_share(image_analogy(p, exact_options(), ao));
  std::printf("pixels matched to themselves: remap off %.1f%%, on %.1f%%\n", 100 * off, 100 * on);
  EXPECT_GT(on, 0.9);
  EXPECT_LT(off, 0.5);
}

// --- FLANN against exact, end to end -----------------------------------------------------

TEST(SphereAnalogy, FlannAgreesWithExactOnMostPixels) {
  const StyleAtlas atlas = drawn_sphere(20, 6, 3);
  const GBuffer gb = ellipsoid(44, 40, 17, 15, 12, 4);
  synth::Options so = exact_options();
  so.band = 4;
  Options ao;
  ao.levels = 2;
  ao.kappa = 0;  // no coherence: a disagreement does not drag its neighbours along as much
  const synth::Result ex = synthesize(atlas, gb, so, ao);
  so.search = synth::Search::FullFlann;  // default trees and checks
  const synth::Result fl = synthesize(atlas, gb, so, ao);
  const double same = share_equal_sources(ex.source, fl.source, ex.coverage);
  const double psnr = psnr8(ex.rgb, fl.rgb);
  std::printf("FLANN picks the exact source at %.1f%% of %lld pixels; PSNR between them %.2f dB\n", 100 * same,
              static_cast<long long>(cv::countNonZero(ex.coverage)), psnr);
  EXPECT_GE(same, 0.9);  // measured 99.9% with 4 trees and 64 checks
  EXPECT_GT(psnr, 30.0);
}

// --- coherence -----------------------------------------------------------------------------

TEST(SphereAnalogy, LargeKappaMakesMostPicksCoherent) {
  const StyleAtlas atlas = drawn_sphere(20, 6, 4);
  const GBuffer gb = ellipsoid(44, 40, 18, 14, 12, 4);
  synth::Options so = exact_options();
  so.band = 4;
  Options ao;
  ao.levels = 2;
  Stats s0, s1;
  ao.kappa = 0;
  synthesize(atlas, gb, so, ao, {}, &s0);
  ao.kappa = 50;
  synthesize(atlas, gb, so, ao, {}, &s1);
  const double c0 = s0.levels[0].coherent_share(), c1 = s1.levels[0].coherent_share();
  std::printf("coherent picks at the finest level: kappa 0 %.1f%%, kappa 50 %.1f%%\n", 100 * c0, 100 * c1);
  EXPECT_LT(c0, 0.05);  // kappa 0: only when the coherent candidate is strictly no worse (ties)
  EXPECT_GT(c1, 0.7);
}

// --- the sphere run ------------------------------------------------------------------------

TEST(SphereAnalogy, FillsObjectAndBandFromTheAtlasAndIsDeterministic) {
  const StyleAtlas atlas = drawn_sphere(20, 6, 5);
  const GBuffer gb = ellipsoid(40, 40, 15, 15, 15, 4);
  synth::Options so;
  so.search = synth::Search::FullFlann;
  so.band = 4;
  so.seed = 11;
  Options ao;
  ao.levels = 2;
  const synth::Result r1 = synthesize(atlas, gb, so, ao);
  const synth::Result r2 = synthesize(atlas, gb, so, ao);
  ASSERT_EQ(r1.rgb.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(r1.rgb, r2.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(r1.source.reshape(1), r2.source.reshape(1), cv::NORM_INF), 0.0);
  EXPECT_EQ(r1.object_pixels, cv::countNonZero(gb.mask));
  EXPECT_GT(r1.band_pixels, 0);
  EXPECT_EQ(cv::countNonZero(r1.coverage), r1.object_pixels + r1.band_pixels);
  // `initial` is the lit-sphere image, as for the targeted search (--dump's envmap.png).
  EXPECT_EQ(cv::norm(r1.initial, lit_sphere(atlas, gb, so.inset, atlas.background), cv::NORM_INF), 0.0);
  // Every covered pixel is a copy of its atlas source; the rest is paper.
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x) {
      const cv::Vec2i s = r1.source.at<cv::Vec2i>(y, x);
      if (r1.coverage.at<std::uint8_t>(y, x)) {
        ASSERT_GE(s[0], 0);
        ASSERT_EQ(r1.rgb.at<cv::Vec3b>(y, x), atlas.rgb.at<cv::Vec3b>(s[1], s[0]));
      } else {
        ASSERT_EQ(s[0], -1);
        ASSERT_EQ(r1.rgb.at<cv::Vec3b>(y, x), atlas.background);
      }
    }
  // The guide works: object pixels come from inside the drawn disc, band pixels from beyond the
  // normal-map disc (the drawn rim and paper).
  int inside_ok = 0, band_ok = 0, band_n = 0;
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x) {
      const cv::Vec2i s = r1.source.at<cv::Vec2i>(y, x);
      if (s[0] < 0) continue;
      const double d = std::hypot(s[0] - atlas.center.x, s[1] - atlas.center.y) / (so.inset * atlas.radius);
      if (gb.mask.at<std::uint8_t>(y, x)) {
        inside_ok += d < 1.0;
      } else {
        ++band_n;
        band_ok += d >= 1.0;
      }
    }
  std::printf("object pixels from inside the disc %.1f%%, band pixels from beyond it %.1f%%\n",
              100.0 * inside_ok / r1.object_pixels, 100.0 * band_ok / band_n);
  EXPECT_GT(inside_ok, 0.95 * r1.object_pixels);
  EXPECT_GT(band_ok, 0.9 * band_n);
}

TEST(SphereAnalogy, SilhouetteOffCoversOnlyTheObject) {
  const StyleAtlas atlas = drawn_sphere(12, 4, 5);
  const GBuffer gb = ellipsoid(24, 24, 9, 9, 9, 3);
  synth::Options so = exact_options();
  so.silhouette = false;
  Options ao;
  ao.levels = 1;
  const synth::Result r = synthesize(atlas, gb, so, ao);
  EXPECT_EQ(r.band_pixels, 0);
  EXPECT_EQ(cv::countNonZero(r.coverage != gb.mask), 0);
}

// --- options -------------------------------------------------------------------------------

TEST(Options, CheckNamesTheField) {
  const auto message = [](auto mutate) {
    Options o;
    mutate(o);
    try {
      o.check();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NO_THROW(Options().check());
  EXPECT_NE(message([](Options& o) { o.levels = 0; }).find("levels = 0"), std::string::npos);
  EXPECT_NE(message([](Options& o) { o.kappa = -1; }).find("kappa"), std::string::npos);
  EXPECT_NE(message([](Options& o) { o.coarse_patch = 4; }).find("coarse_patch"), std::string::npos);
  EXPECT_NE(message([](Options& o) { o.flann_trees = 0; }).find("flann_trees"), std::string::npos);
  EXPECT_NE(message([](Options& o) { o.flann_checks = 0; }).find("flann_checks"), std::string::npos);
  EXPECT_NE(message([](Options& o) { o.guide_weight = 0; }).find("guide_weight"), std::string::npos);
}

TEST(Options, RefusesTargetedSearchTooManyLevelsAndOtherOrders) {
  const StyleAtlas atlas = drawn_sphere(12, 4, 5);
  const GBuffer gb = ellipsoid(24, 24, 9, 9, 9, 3);
  // Each refusal names the field it refuses and its value.
  auto refusal = [&](const synth::Options& so, const Options& ao) {
    try {
      synthesize(atlas, gb, so, ao);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no refusal");
  };
  synth::Options so;  // the default: the coherent mode
  Options ao;
  ao.levels = 1;
  EXPECT_EQ(refusal(so, ao).rfind("search = 'coherent': expected full-flann or full-exact", 0), 0u) << refusal(so, ao);
  so.search = synth::Search::Targeted;
  EXPECT_EQ(refusal(so, ao).rfind("search = 'targeted': expected full-flann or full-exact", 0), 0u) << refusal(so, ao);
  so.search = synth::Search::FullExact;
  ao.levels = 5;  // 24 -> 12 -> 6 -> 3: too small for a 5x5 patch
  try {
    synthesize(atlas, gb, so, ao);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("levels = 5"), std::string::npos) << e.what();
  }
  ao.levels = 1;
  so.order = synth::Order::Random;
  EXPECT_EQ(refusal(so, ao).rfind("order = 'random': expected scanline", 0), 0u) << refusal(so, ao);
}

}  // namespace
}  // namespace ss::analogy
