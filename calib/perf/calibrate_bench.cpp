// Calibration speed: a 12-megapixel photo (4000x3000, synthetic, seeded) must calibrate in under a
// second on the project's 2-core machine; a 720x540 scan for comparison. Single-threaded.
#include <benchmark/benchmark.h>

#include <map>
#include <utility>

#include "ss/calib/calibrate.hpp"
#include "synthetic.hpp"

namespace {

const ss::calib::sets::SynthCase& photo(int w, int h) {
  static std::map<std::pair<int, int>, ss::calib::sets::SynthCase> cache;
  auto it = cache.find({w, h});
  if (it == cache.end()) {
    ss::calib::sets::SynthOptions o;
    o.width = w;
    o.height = h;
    it = cache.emplace(std::make_pair(w, h), ss::calib::sets::make_case(5, o)).first;  // a tilted photo
  }
  return it->second;
}

void BM_Calibrate(benchmark::State& state) {
  const auto& c = photo(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    auto r = ss::calib::calibrate(c.rgb);
    benchmark::DoNotOptimize(r.ellipse.cx);
  }
  state.counters["megapixels"] = c.rgb.total() / 1e6;
}
BENCHMARK(BM_Calibrate)->Args({720, 540})->Args({2000, 1500})->Args({4000, 3000})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
