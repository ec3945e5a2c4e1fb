// Calibration speed: a 12-megapixel photo (4000x3000, synthetic, seeded) must calibrate in under
// half a second on the project's 2-core machine; a 720x540 scan for comparison; and a photographed
// sheet with its corners in view (calibrated through the view that undoes its perspective), 12 MP.
// Wall time: the boundary rays are read on the threads (OpenCV's pool), the rest on one.
#include <benchmark/benchmark.h>

#include <map>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "hard.hpp"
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

// The hard kinds' table-fade sheet with its corners in view (seed 7), made at 1000 x 750 and scaled
// up to 12 MP (making it at full size would warp 48 MP supersampled): the sheet's view is found and
// the sphere fitted in it.
void BM_CalibrateSheet(benchmark::State& state) {
  static const cv::Mat img = [] {
    ss::calib::sets::HardOptions o;
    o.width = 1000;
    o.height = 750;
    cv::Mat big;
    cv::resize(ss::calib::sets::make_hard_case(7, o).rgb, big, cv::Size(4000, 3000), 0, 0, cv::INTER_CUBIC);
    return big;
  }();
  for (auto _ : state) {
    auto r = ss::calib::calibrate(img);
    if (!r.sheet) state.SkipWithError("no sheet view found");
    benchmark::DoNotOptimize(r.ellipse.cx);
  }
  state.counters["megapixels"] = img.total() / 1e6;
}
// Finding the sheet's view and resampling it, alone, on the same 12 MP photo.
void BM_FindSheet(benchmark::State& state) {
  ss::calib::sets::HardOptions o;
  o.width = 1000;
  o.height = 750;
  cv::Mat big;
  cv::resize(ss::calib::sets::make_hard_case(7, o).rgb, big, cv::Size(4000, 3000), 0, 0, cv::INTER_CUBIC);
  for (auto _ : state) {
    auto v = ss::calib::find_sheet(big);
    auto r = ss::calib::rectified_sheet(big, *v);
    benchmark::DoNotOptimize(r.data);
  }
}
BENCHMARK(BM_FindSheet)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CalibrateSheet)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
