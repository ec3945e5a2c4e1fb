// Speed of the ground-truth drawings and the analytic targets at the experiments' scene size.
//   build-procedural/modules/procedural/procedural_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "ss/procedural/procedural.hpp"

namespace sp = ss::procedural;

namespace {

const ss::GBuffer& scene() {
  static const ss::GBuffer gb = [] {
    sp::TargetOptions t;
    t.shape = sp::Shape::Torus;
    t.rotation = {60, 0, 20};
    return sp::analytic_target(t);
  }();
  return gb;
}

void BM_Draw800(benchmark::State& state) {
  sp::StyleOptions o = sp::default_options(static_cast<sp::StyleKind>(state.range(0)));
  o.outline = true;
  state.SetLabel(std::string(sp::to_string(o.kind)));
  const ss::GBuffer& gb = scene();
  for (auto _ : state) benchmark::DoNotOptimize(sp::draw(gb, o).data);
}
BENCHMARK(BM_Draw800)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

void BM_Target800(benchmark::State& state) {
  sp::TargetOptions t;
  t.shape = static_cast<sp::Shape>(state.range(0));
  t.rotation = {60, 0, 20};
  state.SetLabel(std::string(sp::to_string(t.shape)));
  for (auto _ : state) benchmark::DoNotOptimize(sp::analytic_target(t).mask.data);
}
BENCHMARK(BM_Target800)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

void BM_Atlas256(benchmark::State& state) {
  const sp::StyleOptions o = sp::default_options(sp::StyleKind::Hatching);
  for (auto _ : state) benchmark::DoNotOptimize(sp::make_atlas(o).rgb.data);
}
BENCHMARK(BM_Atlas256)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
