// Wall time of full-image Image Analogies for the paper's comparison: a 256x256 atlas and an
// 800x800 target (an ellipsoid filling most of the frame, with its silhouette band).
//   analogy_bench --benchmark_filter=FullFlann/800
//   analogy_bench --benchmark_filter=FullExact      (smaller targets; time grows with target area)
// Each case runs once (a run takes seconds to hours); the counters say what was measured.
#include <benchmark/benchmark.h>

#include "../test/fixtures.hpp"
#include "ss/analogy/analogy.hpp"

namespace {

using namespace ss;

const StyleAtlas& atlas256() {
  // Radius 120 and margin 8: a 257 x 257 atlas.
  static const StyleAtlas a = analogy::testing::drawn_sphere(120, 8, 1);
  return a;
}

void run(benchmark::State& state, synth::Search search) {
  const int n = static_cast<int>(state.range(0));
  const GBuffer gb = analogy::testing::ellipsoid(n, n, 0.45 * n, 0.40 * n, 0.3 * n);
  synth::Options so;
  so.search = search;
  analogy::Options ao;
  ao.levels = static_cast<int>(state.range(1));
  synth::Result r;
  for (auto _ : state) {
    r = analogy::synthesize(atlas256(), gb, so, ao);
    benchmark::DoNotOptimize(r.rgb.data);
  }
  const double px = double(r.object_pixels + r.band_pixels);
  state.counters["target_px"] = n * n;
  state.counters["drawn_px"] = px;
  state.counters["atlas_px"] = atlas256().rgb.total();
  state.counters["index_s"] = r.init_ms / 1000;
  state.counters["search_s"] = r.synthesis_ms / 1000;
  state.counters["us_per_drawn_px"] = 1000 * (r.init_ms + r.synthesis_ms) / px;
}

void BM_FullFlann(benchmark::State& state) { run(state, synth::Search::FullFlann); }
void BM_FullExact(benchmark::State& state) { run(state, synth::Search::FullExact); }

BENCHMARK(BM_FullFlann)->ArgNames({"size", "levels"})->Args({200, 4})->Args({800, 4})
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_FullExact)->ArgNames({"size", "levels"})->Args({50, 4})->Args({100, 4})->Args({200, 4})
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
