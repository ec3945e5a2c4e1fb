// The default (coherent) mode on several threads: the rows run as a wavefront (coherent.cpp), and the
// output must be the same bytes as on one thread, whose sweep coherent_test holds to the definition:
// on real threads, and in the wavefront's lockstep order (SS_SYNTH_WAVEFRONT=lockstep, wavefront.hpp),
// where any read beyond the reach the sweep claims sees an unfinished row above or a row below
// already redrawn, every time; the silhouette pass's threads then draw in the most disordered order
// their waits allow (band_schedule.hpp).
// Fixtures that reach every dependency between rows: random objects with holes, slits and specks,
// objects cut by the image's border, two passes (rows below read back), the tone box wider than the
// patch, patches of two lane chunks, shifted copies, the silhouette pass, and more threads than rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "simd_paths.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/rng.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

using testing::atlas_from;
using testing::ScopedEnv;

StyleAtlas noisy_atlas(std::uint64_t seed, int r) {
  Rng rng(seed);
  return atlas_from(r, 4, {235, 230, 220}, [&](int, int, cv::Vec3d n, bool inside) {
    const double base = inside ? 40 + 180 * std::max(0.0, n.dot(cv::Vec3d(-0.3, 0.5, 0.81))) : 232;
    const auto v = static_cast<uchar>(std::clamp(base + rng.uniform(-40, 40), 0.0, 255.0));
    return cv::Vec3b(v, static_cast<uchar>(v * 0.9), static_cast<uchar>(255 - v / 2));
  });
}

// A random object (testing::random_mask: ellipses reaching past the image's edges, holes, slits,
// specks) with the normals of a bumpy surface, so that c_q sweeps the atlas unevenly.
GBuffer random_object(std::uint64_t seed, int W, int H) {
  Rng rng(seed);
  const cv::Mat mask = testing::random_mask(rng, W, H);
  cv::Mat normals(H, W, CV_32FC3, cv::Scalar(0, 0, 0));
  const double fx = rng.uniform(0.05, 0.3), fy = rng.uniform(0.05, 0.3);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      const double X = (x - W / 2.0) / (0.6 * W) + 0.3 * std::sin(fx * x), Y = -(y - H / 2.0) / (0.6 * H) + 0.3 * std::cos(fy * y);
      cv::Vec3d n(X, Y, std::sqrt(std::max(0.05, 1.0 - std::min(0.95, X * X + Y * Y))));
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(n / cv::norm(n));
    }
  }
  return gbuffer_from_normals(normals, mask, 6);
}

struct Case {
  std::string name;
  Options options;
  GBuffer target;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  const Options d;  // the default mode, silhouette pass on
  for (std::uint64_t seed : {1u, 2u, 3u}) c.push_back({"default, random object " + std::to_string(seed), d, random_object(seed, 97, 71)});
  Options o = d;
  o.passes = 3;
  c.push_back({"three passes", o, random_object(4, 90, 64)});
  o = d;
  o.feedback_radius = 11;  // the box reaches further than the patch
  o.tone_shift = 0.3;
  o.shift_speed = 0.4;  // shifted copies
  c.push_back({"wide tone box, tone shift", o, random_object(5, 80, 60)});
  o = d;
  o.patch = 11;  // two lane chunks per row
  o.window = 5;
  o.passes = 2;
  c.push_back({"patch 11, window 5, two passes", o, random_object(6, 70, 50)});
  o = d;
  o.coherence = false;
  o.tone_balance = 0;
  c.push_back({"no coherence, no balance", o, random_object(7, 64, 48)});
  c.push_back({"an object cut by the image, 5 rows", d, testing::ellipsoid(60, 5, 20.0, 2.0, 30.0, 9.0, 10.0, 3)});
  c.push_back({"a sphere across the image's left edge", d, testing::sphere(50, 40, 3.0, 20.0, 25.0)});
  return c;
}

void expect_same_at_any_thread_count(const char* simd) {
  const ScopedEnv env("SS_SYNTH_SIMD", simd);
  const StyleAtlas A = noisy_atlas(3, 24);
  for (Case& c : cases()) {
    c.options.threads = 1;
    const Result one = synthesize(A, c.target, c.options);
    ASSERT_GT(one.object_pixels, 100) << c.name;
    for (const char* schedule : {"threads", "lockstep"}) {
      const ScopedEnv wavefront("SS_SYNTH_WAVEFRONT", schedule);
      for (int threads : {2, 3, 8}) {
        c.options.threads = threads;
        const Result many = synthesize(A, c.target, c.options);
        const std::string what = c.name + ", " + std::to_string(threads) + " " + schedule + " on " + simd;
        EXPECT_EQ(cv::norm(one.rgb, many.rgb, cv::NORM_INF), 0.0) << what;
        EXPECT_EQ(cv::norm(one.source, many.source, cv::NORM_INF), 0.0) << what;
      }
    }
  }
}

class CoherentThreads : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { SS_SKIP_UNLESS_THE_CPU_RUNS(GetParam()); }
};

TEST_P(CoherentThreads, SameBytesAtAnyThreadCount) { expect_same_at_any_thread_count(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Paths, CoherentThreads, ::testing::Values("avx512", "avx2", "scalar"),
                         [](const auto& info) { return std::string(info.param); });

TEST(CoherentThreads, StopsWhenCancelled) {
  const StyleAtlas A = noisy_atlas(4, 20);
  const GBuffer gb = random_object(8, 60, 50);
  for (int threads : {1, 2, 3}) {
    Options o;
    o.threads = threads;
    ss::request_cancel();
    EXPECT_THROW(synthesize(A, gb, o), ss::Cancelled) << threads;
    ss::cancel_flag().store(false);
    EXPECT_NO_THROW(synthesize(A, gb, o));
  }
}

}  // namespace
}  // namespace ss::synth
