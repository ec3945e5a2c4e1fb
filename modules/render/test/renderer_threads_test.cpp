// Renderers that move between threads, as the studio's sessions move between its server's pool
// threads: each render leaves its context released, so two threads swapping two renderers every
// round draw what each renderer drew alone.
#include <gtest/gtest.h>

#include <array>
#include <barrier>
#include <thread>

#include <opencv2/core.hpp>

#include "ss/mesh/generate.hpp"
#include "ss/render/renderer.hpp"

namespace ss::render {
namespace {

bool same(const GBuffer& a, const GBuffer& b) {
  return cv::norm(a.normals, b.normals, cv::NORM_INF) == 0 && cv::norm(a.mask, b.mask, cv::NORM_INF) == 0;
}

TEST(RendererThreads, TwoRenderersSwappedBetweenTwoThreadsEveryRound) {
  const std::array<mesh::Mesh, 2> meshes = {mesh::build(mesh::torus_knot()), mesh::build(mesh::icosphere(4))};
  std::array<CameraOptions, 2> cams;
  cams[0].width = cams[0].height = 160;
  cams[1].width = 120;
  cams[1].height = 90;
  cams[1].azimuth = 35;
  std::array<Renderer, 2> renderers;
  std::array<GBuffer, 2> reference;
  for (int k = 0; k < 2; ++k) {
    const GBuffer gb = renderers[k].render(meshes[k], cams[k]);
    reference[k].normals = gb.normals.clone();
    reference[k].mask = gb.mask.clone();
  }

  constexpr int kRounds = 24;
  std::barrier round_done(2);
  std::array<int, 2> mismatches = {0, 0};
  const auto work = [&](int thread) {
    for (int round = 0; round < kRounds; ++round) {
      const int k = (thread + round) % 2;  // the renderer the other thread used last round
      if (!same(renderers[k].render(meshes[k], cams[k]), reference[k])) ++mismatches[thread];
      round_done.arrive_and_wait();
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(mismatches[0] + mismatches[1], 0);
}

}  // namespace
}  // namespace ss::render
