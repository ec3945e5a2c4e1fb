// The vector matchers (AVX2 and AVX-512F, with and without early termination; see synth README,
// "Speed") against a plain brute-force BESTMATCH written here, and the threaded wavefront against
// the sequential sweep. Each path is its own case (Paths/Speed.*/avx512, avx2, scalar); one this CPU
// cannot run is skipped by name (simd_paths.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "fixtures.hpp"
#include "simd_paths.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

using testing::atlas_from;
using testing::ellipsoid;

struct Env {  // sets SS_SYNTH_SIMD and SS_SYNTH_EARLY for one scope
  Env(const char* simd, const char* early) : simd_("SS_SYNTH_SIMD", simd), early_("SS_SYNTH_EARLY", early) {}
  testing::ScopedEnv simd_, early_;
};

float lum_or(const cv::Mat& img, int x, int y, cv::Vec3b outside) {
  if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) return luminance(outside);
  return luminance(img.at<cv::Vec3b>(y, x));
}

// The object sweep (scan-line, luminance, no silhouette pass), from the definition: every
// candidate's weighted sum in row-major offset order; the centre first, replaced only when strictly
// closer. Returns the source map (the atlas pixel each object pixel copies; (-1, -1) elsewhere):
// tied candidates often have the same colour, so the choice shows in the sources, not the image.
cv::Mat brute_force(const StyleAtlas& A, const GBuffer& gb, const Options& o) {
  cv::Mat out = lit_sphere(A, gb, o.inset, A.background);
  cv::Mat source(out.size(), CV_32SC2, cv::Scalar(-1, -1));
  const int h = o.patch / 2, wh = o.window / 2;
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      if (!gb.mask.at<uchar>(y, x)) continue;
      const cv::Point2d p = A.normal_to_pixel(cv::Vec3d(gb.normals.at<cv::Vec3f>(y, x)), o.inset);
      const cv::Point c(std::clamp<int>(int(std::lround(p.x)), wh, A.rgb.cols - 1 - wh),
                        std::clamp<int>(int(std::lround(p.y)), wh, A.rgb.rows - 1 - wh));
      auto dist = [&](cv::Point k) {
        float sum = 0.f;
        for (int dy = -h; dy <= h; ++dy) {
          for (int dx = -h; dx <= h; ++dx) {
            const float w = o.weighting == Weighting::Uniform
                                ? 1.f
                                : static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2.0 * o.sigma * o.sigma)));
            const float d = lum_or(A.rgb, k.x + dx, k.y + dy, A.background) - lum_or(out, x + dx, y + dy, A.background);
            sum += w * (d * d);
          }
        }
        return sum;
      };
      cv::Point b = c;
      float best = dist(c);
      for (int dy = -wh; dy <= wh; ++dy) {
        for (int dx = -wh; dx <= wh; ++dx) {
          const float d = dist(c + cv::Point(dx, dy));
          if (d < best) {
            best = d;
            b = c + cv::Point(dx, dy);
          }
        }
      }
      out.at<cv::Vec3b>(y, x) = A.rgb.at<cv::Vec3b>(b);
      source.at<cv::Vec2i>(y, x) = {b.x, b.y};
    }
  }
  return source;
}

// Random pixels of `levels` grey levels per channel; with block > 1, constant in block x block
// squares (then many candidates have the very same neighbourhood: exact ties everywhere).
StyleAtlas random_atlas(std::uint64_t seed, int r, int margin, int levels, int block = 1) {
  Rng rng(seed);
  const int S = 2 * (r + margin) + 1, nb = (S + block - 1) / block;
  std::vector<cv::Vec3b> blocks(static_cast<std::size_t>(nb * nb));
  for (cv::Vec3b& p : blocks)
    for (int c = 0; c < 3; ++c) p[c] = static_cast<uchar>(rng.below(levels) * (255 / (levels - 1)));
  return atlas_from(r, margin, {240, 235, 220}, [&](int x, int y, cv::Vec3d, bool) {
    return blocks[static_cast<std::size_t>((y / block) * nb + x / block)];
  });
}

GBuffer random_shape(std::uint64_t seed, int W, int H) {
  Rng rng(seed);
  GBuffer gb = ellipsoid(W, H, W / 2.0 + rng.uniform(-3, 3), H / 2.0 + rng.uniform(-3, 3), rng.uniform(6, W / 2.0 - 3),
                         rng.uniform(6, H / 2.0 - 3), rng.uniform(5, 20), 4);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!gb.mask.at<uchar>(y, x)) continue;
      cv::Vec3f& n = gb.normals.at<cv::Vec3f>(y, x);
      n += cv::Vec3f(float(rng.uniform(-0.15, 0.15)), float(rng.uniform(-0.15, 0.15)), 0.f);
      if (n[2] < 0.05f) n[2] = 0.05f;
      n /= float(cv::norm(n));
    }
  return gb;
}

class Speed : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { SS_SKIP_UNLESS_THE_CPU_RUNS(GetParam()); }
};

TEST_P(Speed, EveryVectorPathEqualsTheBruteForceDefinition) {
  const char* simd = GetParam();
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    // Seeds 2 and 4: 2 grey levels per channel in 4 x 4 blocks, so that many candidates score
    // exactly the same and the tie rule decides (at 262 of the pixels over all cases: a path that
    // took the first minimum instead of the centre fails).
    const StyleAtlas A = seed % 2 ? random_atlas(seed, 12, 4, 256) : random_atlas(seed, 12, 4, 2, 4);
    const GBuffer gb = random_shape(seed + 300, 36, 30);
    for (int window : {3, 5, 7}) {
      for (int patch : {3, 5, 7}) {
        Options o = preset("paper");
        o.window = window;
        o.patch = patch;
        o.silhouette = false;
        o.weighting = seed == 3 ? Weighting::Uniform : Weighting::Gaussian;
        const cv::Mat ref = brute_force(A, gb, o);
        for (const char* early : {"0", "1"}) {
          Env env(simd, early);
          EXPECT_EQ(cv::norm(synthesize(A, gb, o).source, ref, cv::NORM_INF), 0.0)
              << simd << " early " << early << " seed " << seed << " window " << window << " patch " << patch;
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 4 * 9 * 2);
}

// With the silhouette pass and several threads: every path gives the portable sequential bytes
// (which Synth.PortableFallbackEqualsBruteForceReferenceToo holds to the full reference).
TEST_P(Speed, ThreadedVectorPathsEqualTheSequentialPortableSweep) {
  const char* simd = GetParam();
  const StyleAtlas A = random_atlas(7, 20, 6, 256);
  const GBuffer gb = random_shape(8, 150, 120);  // rows longer than the wavefront's step and lag
  Options o = preset("paper");
  o.band = 4;
  Result seq;
  {
    Env env("scalar", "0");
    seq = synthesize(A, gb, o);
  }
  for (const char* early : {"0", "1"}) {
    for (int threads : {1, 2, 3}) {
      Env env(simd, early);
      o.threads = threads;
      const Result r = synthesize(A, gb, o);
      EXPECT_EQ(cv::norm(r.rgb, seq.rgb, cv::NORM_INF), 0.0) << simd << " early " << early << " threads " << threads;
      EXPECT_EQ(cv::norm(r.source, seq.source, cv::NORM_INF), 0.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, Speed, ::testing::Values("avx512", "avx2", "scalar"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace ss::synth
