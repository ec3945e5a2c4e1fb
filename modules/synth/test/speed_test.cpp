// The vector matchers (AVX2 and AVX-512F, with and without early termination; see synth README,
// "Speed") against the plain brute-force reference (paper_reference.hpp), and the threaded wavefront against
// the sequential sweep. Each path is its own case (Paths/Speed.*/avx512, avx2, scalar); one this CPU
// cannot run is skipped by name (simd_paths.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "fixtures.hpp"
#include "paper_reference.hpp"
#include "simd_paths.hpp"
#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/rng.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

using testing::atlas_from;
using testing::random_atlas;
using testing::random_shape;
using testing::reference_synthesize;

struct Env {  // sets SS_SYNTH_SIMD and SS_SYNTH_EARLY for one scope
  Env(const char* simd, const char* early) : simd_("SS_SYNTH_SIMD", simd), early_("SS_SYNTH_EARLY", early) {}
  testing::ScopedEnv simd_, early_;
};

class Speed : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { SS_SKIP_UNLESS_THE_CPU_RUNS(GetParam()); }
};

TEST_P(Speed, EveryVectorPathEqualsTheBruteForceDefinition) {
  const char* simd = GetParam();
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    // Seeds 2 and 4: 2 grey levels per channel in 4 x 4 blocks, so that many candidates score
    // exactly the same and the tie rule decides (242 pixels over all cases take another source when a path
    // takes the first minimum instead of the centre).
    const StyleAtlas A = seed % 2 ? random_atlas(seed, 12, 4, 256) : random_atlas(seed, 12, 4, 2, 4);
    const GBuffer gb = random_shape(seed + 300, 36, 30);
    for (int window : {3, 5, 7}) {
      for (int patch : {3, 5, 7}) {
        Options o = preset("paper");
        o.window = window;
        o.patch = patch;
        o.silhouette = false;
        o.weighting = seed == 3 ? Weighting::Uniform : Weighting::Gaussian;
        const cv::Mat ref = reference_synthesize(A, gb, o).source;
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
