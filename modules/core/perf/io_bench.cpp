// Speed of what analogy_render reads and writes for a normal-map render (the process's load and
// write stages): an 800 x 800 sphere's 16-bit normal map and mask read into a G-buffer, the
// bundled 256 px pencil atlas read, and an 800 x 800 image made of the atlas's pixels (the lit
// sphere: copies of drawn pixels, as a synthesised image is) encoded as PNG in each of the two
// ways codecs.hpp names (counter bytes: the file's size) and written as write_image writes it.
//   build/modules/core/io_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "codecs.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/lit_sphere.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kAtlas = std::string(SS_SOURCE_DIR) + "/data/styles/pencil_hatching.json";

// synth_bench's target: a sphere of radius 0.45 of the side.
ss::GBuffer sphere(int size) {
  cv::Mat normals(size, size, CV_32FC3, cv::Scalar(0, 0, 0)), mask(size, size, CV_8UC1, cv::Scalar(0));
  const double c = (size - 1) / 2.0, r = 0.45 * size;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double nx = (x - c) / r, ny = -(y - c) / r, rr = nx * nx + ny * ny;
      if (rr >= 1) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(nx), float(ny), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  }
  return ss::gbuffer_from_normals(normals, mask, 10);
}

struct Files {
  fs::path dir = fs::temp_directory_path() / ("ss_io_bench_" + std::to_string(::getpid()));
  std::string normals = (dir / "normals.png").string(), mask = (dir / "mask.png").string();
  Files() {
    fs::create_directories(dir);
    const ss::GBuffer gb = sphere(800);
    ss::write_image(normals, ss::encode_normals(gb));
    ss::write_image(mask, gb.mask);
  }
  ~Files() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

cv::Mat rendered() {
  const ss::StyleAtlas atlas = ss::load_atlas(kAtlas);
  return ss::lit_sphere(atlas, sphere(800), 0.97, atlas.background);
}

void BM_LoadNormalMap(benchmark::State& state) {
  const Files f;
  for (auto _ : state) benchmark::DoNotOptimize(ss::load_gbuffer(f.normals, f.mask, 10).normals.data);
}
BENCHMARK(BM_LoadNormalMap)->Unit(benchmark::kMillisecond);

void BM_LoadAtlas(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(ss::load_atlas(kAtlas).rgb.data);
}
BENCHMARK(BM_LoadAtlas)->Unit(benchmark::kMillisecond);

// Arg 0: kPngFast (what write_image writes), 1: kPngImgcodecs (imgcodecs' bytes at level 6).
void BM_EncodePng(benchmark::State& state) {
  const cv::Mat rgb = rendered();
  const ss::codecs::PngSettings s = state.range(0) ? ss::codecs::kPngImgcodecs : ss::codecs::kPngFast;
  std::size_t bytes = 0;
  for (auto _ : state) bytes = ss::codecs::encode_png(rgb, s).size();
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng)->ArgNames({"imgcodecs"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The write stage: encode and write atomically.
void BM_WriteImage(benchmark::State& state) {
  const Files f;
  const cv::Mat rgb = rendered();
  const std::string out = (f.dir / "out.png").string();
  for (auto _ : state) ss::write_image(out, rgb);
}
BENCHMARK(BM_WriteImage)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
