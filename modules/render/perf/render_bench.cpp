// G-buffer rendering speed at 800x800: a bunny-sized mesh (about 70k triangles) and a 1M-triangle
// mesh, both closed torus knots generated here, with the context kept (the normal case) and with a
// new context per render. The 1M-triangle case also runs open (back faces not culled), and the
// bundled bunny, when data/meshes/bunny.obj is present. The surface-map render (the G-buffer with
// the triangle index and barycentric coordinates per pixel) and the exact motion between two views
// one degree apart (compute_motion alone, both surface maps rendered beforehand) run on the same
// meshes. Times are wall-clock milliseconds.
//   build/modules/render/render_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <map>

#include "ss/mesh/generate.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/renderer.hpp"

namespace {

// segments x sides x 2 triangles: 1100 x 32 x 2 = 70,400 and 8192 x 64 x 2 = 1,048,576.
const ss::mesh::Mesh& knot(int segments, int sides, bool open) {
  static std::map<std::tuple<int, int, bool>, ss::mesh::Mesh> cache;
  auto key = std::make_tuple(segments, sides, open);
  auto it = cache.find(key);
  if (it == cache.end()) {
    ss::mesh::TorusKnotOptions o;
    o.segments = segments;
    o.sides = sides;
    ss::mesh::Mesh m = ss::mesh::build(ss::mesh::torus_knot(o));
    if (open) m.report.closed = false;  // render as an open mesh would be: both sides of every face
    it = cache.emplace(key, std::move(m)).first;
  }
  return it->second;
}

const ss::mesh::Mesh* bunny() {
  static const ss::mesh::Mesh* m = [] {
    const std::string path = std::string(SS_SOURCE_DIR) + "/data/meshes/bunny.obj";
    return std::filesystem::exists(path) ? new ss::mesh::Mesh(ss::mesh::load(path)) : nullptr;
  }();
  return m;
}

// CPU time of the whole process (main thread and llvmpipe's rasteriser threads), in ms.
double process_cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// all_threads_ms: CPU per iteration summed over every thread. On a busy machine the wall time
// ("Time") waits for CPU; on an idle one it lies between all_threads_ms / cores and all_threads_ms.
void report(benchmark::State& state, const ss::mesh::Mesh& m, double cpu_ms) {
  state.counters["triangles"] = double(m.triangles.size());
  state.counters["all_threads_ms"] = cpu_ms / double(state.iterations());
}

void render_kept(benchmark::State& state, const ss::mesh::Mesh& m) {
  ss::render::Renderer r;
  (void)r.render(m);  // first render: shader compilation and buffer allocation
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    ss::GBuffer gb = r.render(m);
    benchmark::DoNotOptimize(gb.mask.data);
  }
  report(state, m, process_cpu_ms() - cpu0);
}

void render_new_context(benchmark::State& state, const ss::mesh::Mesh& m) {
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    ss::render::Renderer r;
    ss::GBuffer gb = r.render(m);
    benchmark::DoNotOptimize(gb.mask.data);
  }
  report(state, m, process_cpu_ms() - cpu0);
}

void render_with_surface(benchmark::State& state, const ss::mesh::Mesh& m) {
  ss::render::Renderer r;
  const ss::render::Camera cam = ss::render::frame(m.bounding_sphere(), {});
  ss::render::SurfaceMap surface;
  (void)r.render(m, cam, ss::kDefaultBand, surface);
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    ss::GBuffer gb = r.render(m, cam, ss::kDefaultBand, surface);
    benchmark::DoNotOptimize(surface.barycentric.data);
  }
  report(state, m, process_cpu_ms() - cpu0);
}

void motion_one_degree(benchmark::State& state, const ss::mesh::Mesh& m) {
  ss::render::Renderer r;
  ss::render::CameraOptions o;
  ss::render::SurfaceMap here, there;
  r.render(m, ss::render::frame(m.bounding_sphere(), o), 0, here);
  o.azimuth = 1;
  r.render(m, ss::render::frame(m.bounding_sphere(), o), 0, there);
  ss::motion::MotionField field;
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    ss::render::compute_motion(here, m, there, m, field);
    benchmark::DoNotOptimize(field.motion.data);
  }
  report(state, m, process_cpu_ms() - cpu0);
}

void BM_Render70k(benchmark::State& s) { render_kept(s, knot(1100, 32, false)); }
void BM_Render1M(benchmark::State& s) { render_kept(s, knot(8192, 64, false)); }
void BM_Render1M_Open(benchmark::State& s) { render_kept(s, knot(8192, 64, true)); }
void BM_RenderWithContext70k(benchmark::State& s) { render_new_context(s, knot(1100, 32, false)); }
void BM_RenderWithContext1M(benchmark::State& s) { render_new_context(s, knot(8192, 64, false)); }
void BM_RenderBunny(benchmark::State& s) {
  if (!bunny()) {
    s.SkipWithError("data/meshes/bunny.obj not found");
    return;
  }
  render_kept(s, *bunny());
}
void BM_RenderWithSurface70k(benchmark::State& s) { render_with_surface(s, knot(1100, 32, false)); }
void BM_RenderWithSurface1M(benchmark::State& s) { render_with_surface(s, knot(8192, 64, false)); }
void BM_Motion70k(benchmark::State& s) { motion_one_degree(s, knot(1100, 32, false)); }
void BM_Motion1M(benchmark::State& s) { motion_one_degree(s, knot(8192, 64, false)); }
void BM_ContextOnly(benchmark::State& state) {
  for (auto _ : state) {
    ss::render::Renderer r;
    benchmark::DoNotOptimize(&r);
  }
}

BENCHMARK(BM_Render70k)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render1M_Open)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderBunny)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderWithContext70k)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderWithContext1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderWithSurface70k)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderWithSurface1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Motion70k)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Motion1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ContextOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
