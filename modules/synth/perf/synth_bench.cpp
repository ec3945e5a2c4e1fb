// Speed of Style Spheres at the paper's setting: an 800 x 800 output from a 256 x 256 atlas,
// single-threaded, synthesis plus silhouette pass (the paper reports 11 s).
//   build-synth/modules/synth/synth_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include "ss/core/rng.hpp"
#include "ss/synth/synth.hpp"

namespace {

// A 256 x 256 atlas of a shaded sphere with paper grain: radius 120, margin 7.
ss::StyleAtlas make_atlas() {
  ss::StyleAtlas a;
  a.rgb = cv::Mat(256, 256, CV_8UC3);
  a.center = {127.5, 127.5};
  a.radius = 120;
  a.margin = 7;
  a.background = {240, 236, 228};
  ss::Rng rng(1);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const cv::Vec3d n = a.pixel_to_normal({double(x), double(y)});
      const bool in = std::hypot(x - a.center.x, y - a.center.y) < a.radius;
      const double shade = in ? 60 + 170 * std::max(0.0, n.dot(cv::normalize(cv::Vec3d(-0.4, 0.5, 0.77)))) : 236;
      const double v = std::clamp(shade + rng.uniform(-25, 25), 0.0, 255.0);
      a.rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(v), uchar(v * 0.95), uchar(v * 0.9));
    }
  return a;
}

// An 800 x 800 target: a sphere of radius 360 (about 400 000 object pixels, 22 000 band pixels).
ss::GBuffer make_target(int size) {
  cv::Mat normals(size, size, CV_32FC3, cv::Scalar(0, 0, 0)), mask(size, size, CV_8UC1, cv::Scalar(0));
  const double c = (size - 1) / 2.0, r = 0.45 * size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double nx = (x - c) / r, ny = -(y - c) / r, rr = nx * nx + ny * ny;
      if (rr >= 1) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(nx), float(ny), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  return ss::gbuffer_from_normals(normals, mask, 10);
}

void BM_Synthesize(benchmark::State& state) {
  const ss::StyleAtlas atlas = make_atlas();
  const ss::GBuffer gb = make_target(static_cast<int>(state.range(0)));
  ss::synth::Options o;
  o.threads = static_cast<int>(state.range(1));
  o.feature = state.range(2) ? ss::synth::Feature::Rgb : ss::synth::Feature::Luminance;
  double synth_ms = 0, sil_ms = 0;
  for (auto _ : state) {
    const ss::synth::Result r = ss::synth::synthesize(atlas, gb, o);
    benchmark::DoNotOptimize(r.rgb.data);
    synth_ms = r.synthesis_ms;
    sil_ms = r.silhouette_ms;
  }
  state.counters["synthesis_ms"] = synth_ms;
  state.counters["silhouette_ms"] = sil_ms;
}
BENCHMARK(BM_Synthesize)
    ->ArgNames({"size", "threads", "rgb"})
    ->Args({800, 1, 0})
    ->Args({800, 2, 0})
    ->Args({800, 1, 1})
    ->Args({400, 1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
