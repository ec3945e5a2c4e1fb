// Speed of Style Spheres at the paper's setting: 400, 800 (the paper's 11 s case) and 1600 px
// square outputs from a 256 x 256 atlas, synthesis plus silhouette pass, on one thread and all
// cores; BM_Coherent times the default (coherent) mode on the same inputs, BM_PaperSheet the paper
// background of the output. SS_SYNTH_SIMD=scalar in the environment times the portable (non-AVX2) matcher.
//   build-synth/modules/synth/synth_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "ss/core/rng.hpp"
#include "ss/synth/compose.hpp"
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

// Whole synthesize() call (init, synthesis, silhouette pass) with `o` at size state.range(0).
// Time column: wall; CPU column: the whole process (all threads). Counters: the stages' wall times
// of the last run as in --stats, and items/s = drawn pixels (object + band) per second of wall
// time: constant over sizes when the time is linear in the output pixels.
void run_synthesize(benchmark::State& state, const ss::synth::Options& o, ss::synth::ResultImages images = {}) {
  const ss::StyleAtlas atlas = make_atlas();
  const ss::GBuffer gb = make_target(static_cast<int>(state.range(0)));
  ss::synth::Result r;
  for (auto _ : state) {
    r = ss::synth::synthesize(atlas, gb, o, images);
    benchmark::DoNotOptimize(r.rgb.data);
  }
  state.SetItemsProcessed(state.iterations() * (r.object_pixels + r.band_pixels));
  state.counters["init_ms"] = r.init_ms;
  state.counters["synthesis_ms"] = r.synthesis_ms;
  state.counters["silhouette_ms"] = r.silhouette_ms;
  state.counters["synth+sil_ms"] = r.synthesis_ms + r.silhouette_ms;
}

// The paper's targeted search.
void BM_Synthesize(benchmark::State& state) {
  ss::synth::Options o = ss::synth::preset("paper");
  o.threads = static_cast<int>(state.range(1));
  o.feature = state.range(2) ? ss::synth::Feature::Rgb : ss::synth::Feature::Luminance;
  run_synthesize(state, o);
}
// 400, 800, 1600 px squares from the 256 px atlas, one thread and all cores (threads = 0); RGB
// features at 800 on one thread.
BENCHMARK(BM_Synthesize)
    ->ArgNames({"size", "threads", "rgb"})
    ->ArgsProduct({{400, 800, 1600}, {1, 0}, {0}})
    ->Args({800, 1, 1})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The default mode (preset "coherent", synth README "Beyond the paper") on the same inputs, without
// the initial image (as analogy_render without --dump): the budget is three times
// BM_Synthesize's synthesis time at the same size and threads.
void BM_Coherent(benchmark::State& state) {
  ss::synth::Options o = ss::synth::preset("coherent");
  o.threads = static_cast<int>(state.range(1));
  run_synthesize(state, o, {.initial = false});
}
BENCHMARK(BM_Coherent)
    ->ArgNames({"size", "threads"})
    ->ArgsProduct({{400, 800, 1600}, {1, 0}})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same call with search = envmap: only the initial image (lit sphere, band starts, planes),
// so that BM_Synthesize minus BM_Init is the CPU of the synthesis and silhouette pass.
void BM_Init(benchmark::State& state) {
  const ss::StyleAtlas atlas = make_atlas();
  const ss::GBuffer gb = make_target(static_cast<int>(state.range(0)));
  ss::synth::Options o = ss::synth::preset("paper");
  o.search = ss::synth::Search::Envmap;
  for (auto _ : state) {
    const ss::synth::Result r = ss::synth::synthesize(atlas, gb, o);
    benchmark::DoNotOptimize(r.rgb.data);
  }
}
BENCHMARK(BM_Init)->ArgNames({"size"})->Arg(400)->Arg(800)->Arg(1600)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);

// The paper background of an image of size x size (background_sheet: the paper texture from the
// atlas's cleanest corner, 31 px here), which analogy_render makes beside the synthesis.
void BM_PaperSheet(benchmark::State& state) {
  const ss::StyleAtlas atlas = make_atlas();
  const int size = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const cv::Mat sheet = ss::synth::background_sheet(atlas, ss::synth::Background{}, {size, size});
    benchmark::DoNotOptimize(sheet.data);
  }
}
BENCHMARK(BM_PaperSheet)->ArgNames({"size"})->Arg(400)->Arg(800)->Arg(1600)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
