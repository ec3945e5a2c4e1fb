// analogy_render: render G-buffers (meshes, or a normal map) in the style of a drawn sphere.
//
//   analogy_render --style STYLE (--mesh MESH... | --normals N.png [--mask M.png]) --out OUT [flags]
//
// One call may render several meshes and views (batch.hpp): the style is loaded once, each mesh
// once, and one renderer context serves them all; each render writes what a single call would.
// Or one sequence (--frames, --camera-path, --mesh-sequence: sequence_run.hpp), the same way.
// Exit codes (ss/core/exit_codes.hpp): 0 ok, 1 other failure, 2 bad or contradicting flags (outputs
// included, before any work), 3 a bad input file, 4 no sphere in a plain-image style, 5 interrupted
// (SIGINT or SIGTERM: the run stops at the next row and removes its temporaries; renders finished
// before stay whole, the one under way writes nothing, and no manifest is written; a second signal
// exits at once). The command line is parsed by cli.cpp. Errors are one line on stderr,
// "analogy_render: <message>".
//
// Two programs are built from this file. analogy_render_full links everything this build has.
// analogy_render (SS_HANDS_OVER) links no more than a normal-map render needs, so that it starts in
// a few ms instead of a few hundred (OSMesa brings LLVM, Ceres its solvers, assimp and OpenMesh
// their formats): it runs the renders from normal maps with atlas styles and plain images with
// --disc itself, and hands the command line, unchanged, to analogy_render_full (exec) for meshes,
// calibrated styles and full-image analogies.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <future>
#include <iostream>
#include <optional>
#include <string>

#include <malloc.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "cli.hpp"
#include "dump.hpp"
#include "ss/apps/motion_steps.hpp"
#include "stats.hpp"
#include "ss/core/core.hpp"
#include "ss/core/exit_codes.hpp"
#include "ss/core/row_bands.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/synth.hpp"

// What this program runs itself: all the build has, or (SS_HANDS_OVER) no mesh, calibration or
// full-image analogy.
#if SS_HANDS_OVER
#define SS_RUNS_MESHES 0
#define SS_RUNS_CALIB 0
#define SS_RUNS_ANALOGY 0
#else
#define SS_RUNS_MESHES (SS_HAVE_RENDER && SS_HAVE_MESH)
#define SS_RUNS_CALIB SS_HAVE_CALIB
#define SS_RUNS_ANALOGY SS_HAVE_ANALOGY
#endif

#if SS_RUNS_MESHES
#if SS_HAVE_SEQUENCE
#include "sequence_run.hpp"
#endif
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera_matrices.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/renderer.hpp"
#endif
#if SS_RUNS_CALIB
#include "ss/calib/calibrate.hpp"
#endif
#if SS_RUNS_ANALOGY
#include "ss/analogy/analogy.hpp"
#endif

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

using ss::UsageError;
using ss::apps::AnalogyRenderArgs;

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// STYLE: an atlas JSON, a bundled style's name (ss/core/data_paths.hpp), or a plain image with
// --disc, or a plain image whose disc the calibrator finds (inscribed in the image when this build
// has no calibrator).
ss::StyleAtlas load_style(const AnalogyRenderArgs& a, std::string& how) {
  const std::optional<fs::path> bundled = ss::find_bundled_style(a.style);
  if (bundled && a.has_disc) throw UsageError("--disc is for plain-image styles; '" + a.style + "' is a bundled atlas");
  const std::string style = bundled ? bundled->string() : a.style;
  if (a.style_is_atlas || bundled) {
    how = "atlas";
    ss::AtlasLoadOptions lo;
    lo.allow_image_outside_folder = a.allow_atlas_outside;
    return ss::load_atlas(style, lo);
  }
  const cv::Mat img = ss::load_rgb8(style);
  if (a.has_disc) {
    how = "disc";
    try {
      return ss::StyleAtlas::from_image(img, a.disc_cx, a.disc_cy, a.disc_r, 16);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--disc: ") + e.what());
    }
  }
#if SS_RUNS_CALIB
  how = "calibrated";
  try {
    return ss::calib::calibrate(img).atlas;
  } catch (const ss::calib::NoSphereError& e) {  // readable, but no sphere in it: exit code 4
    throw ss::NothingFoundError("style '" + style + "': " + e.what());
  } catch (const ss::InputError& e) {
    const std::string msg = e.what();
    if (msg.find(style) != std::string::npos) throw;
    ss::fail_input("style", style, msg);
  } catch (const std::invalid_argument& e) {  // e.g. too small to hold a sphere
    ss::fail_input("style", style, e.what());
  }
#elif !SS_HAVE_CALIB
  how = "inscribed";
  const double r = std::min(img.cols, img.rows) / 2.0;
  return ss::StyleAtlas::from_image(img, (img.cols - 1) / 2.0, (img.rows - 1) / 2.0, r, 16);
#else
  throw std::logic_error("a style to calibrate reached analogy_render: analogy_render_full runs those");
#endif
}

#if SS_RUNS_MESHES
// --camera-matrix: a camera the file cannot describe is a bad input file, like a bad mesh.
ss::render::Camera read_camera(const std::string& path) {
  const ss::render::CameraMatrices m = ss::render::read_camera_matrices(path);
  try {
    return ss::render::camera_from_matrices(m);
  } catch (const std::invalid_argument& e) {
    ss::fail_input("camera matrices", path, e.what());
  }
}
#endif

constexpr int kExitInterrupted = ss::exit_code::interrupted;

extern "C" void on_signal(int) {
  // Async-signal-safe only: an atomic flag, unlink() over a fixed table, write() and _exit().
  static volatile std::sig_atomic_t seen = 0;
  ss::remove_pending_temporaries_from_signal_handler();
  if (seen) {
    static const char msg[] = "analogy_render: interrupted\n";
    [[maybe_unused]] const auto n = ::write(ss::stderr_fd_for_signal_handler(), msg, sizeof msg - 1);
    ::_exit(kExitInterrupted);
  }
  seen = 1;
  ss::request_cancel();
}

// The signals the handler catches, as a set.
sigset_t caught_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

#if SS_HANDS_OVER
// What only analogy_render_full runs: a mesh, a plain-image style to calibrate, a full-image analogy.
bool needs_full_program(const AnalogyRenderArgs& a) {
  if (a.full || a.sequence.on) return true;
  for (const ss::apps::Job& job : a.jobs) {
    if (!job.mesh.empty()) return true;
  }
  const bool atlas = a.style_is_atlas || ss::find_bundled_style(a.style);
  return SS_HAVE_CALIB && !atlas && !a.has_disc;
}

// Runs analogy_render_full (beside this program in the build, SS_FULL_PROGRAM from it when
// installed) on the same command line. SIGINT and SIGTERM stay blocked across the exec, so that
// one arriving then waits for the other program's handler (its main unblocks them).
[[noreturn]] void hand_over(char** argv) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  fs::path full = self.parent_path() / "analogy_render_full";
  if (!fs::exists(full, ec)) full = self.parent_path() / SS_FULL_PROGRAM;
  const sigset_t set = caught_signals();
  sigprocmask(SIG_BLOCK, &set, nullptr);
  ::execv(full.c_str(), argv);
  const int error = errno;
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
  throw std::runtime_error("cannot run " + full.string() + " (meshes, calibration and full-image analogies): " +
                           std::strerror(error));
}
#endif

int run(int argc, char** argv) {
  const auto t_start = Clock::now();
  const auto parsed = ss::apps::parse_analogy_render_args(argc, argv);
  if (!parsed.options) return ss::finish_parse("analogy_render", parsed);
  const AnalogyRenderArgs& a = *parsed.options;
  const ss::synth::Options& o = a.synth;
#if SS_HANDS_OVER
  if (needs_full_program(a)) hand_over(argv);
#endif
  ss::throw_if_cancelled();  // a signal during start-up and parsing
  // OpenCV's own loops (colour conversions, the distance transform) hand rows to a pool of its
  // own, process-wide: held to --threads too (0 runs them on the calling thread).
  const int threads = ss::thread_count(o.threads);
  cv::setNumThreads(threads == 1 ? 0 : threads);
#if SS_RUNS_MESHES
  // OSMesa's own threads too, before the first renderer: a still's drawing may take every thread
  // (the caller waits for it); a sequence's render is a stage of its pipeline, on a thread of its
  // own beside the synthesis, and draws there. At 1 no shader cache either (its writer is a thread).
  ss::render::limit_renderer_threads(threads == 1 || a.sequence.on ? 0 : threads, threads > 1);
#endif

  // With more than one thread (--threads), what a render waits for is made beside what comes
  // before it: the normal map beside the style, the atlas tables beside the normal map, the sheet
  // beside the synthesis. With one, each is made on this thread when it is needed, in that order.
  const std::launch ahead = ss::launch_policy(threads);
  // The normal map (when a render reads one: it is the same for all) loads on a thread of its own
  // while the style loads, once, for every render. A style's error comes first, as it would on one
  // thread: the map's load is waited for on the way out, and its error dropped.
  const auto t_load0 = Clock::now();
  std::future<ss::GBuffer> gbuffer_ahead;
  const bool reads_normals =
      !a.sequence.on && std::any_of(a.jobs.begin(), a.jobs.end(), [](const ss::apps::Job& j) { return j.mesh.empty(); });
  if (reads_normals) {
    gbuffer_ahead = std::async(ahead, [&a, &o] { return ss::load_gbuffer(a.normals, a.mask, o.band, o.threads); });
  }
  std::string style_how;
  const ss::StyleAtlas atlas = load_style(a, style_how);
  [[maybe_unused]] const double style_ms = ms(t_load0, Clock::now());  // a sequence's load
  ss::throw_if_cancelled();
  // What the synthesis reads of the atlas alone, made on a thread while the G-buffer loads (its
  // errors are the synthesis's own: it throws them itself). On one thread the synthesis makes it.
  std::future<void> prepared;
  if (!a.full && ahead == std::launch::async) {
    prepared = std::async(std::launch::async, [&atlas, &o] { ss::synth::prepare(atlas, o); });
  }
#if SS_HAVE_SEQUENCE && SS_RUNS_MESHES
  if (a.sequence.on) {
    ss::apps::run_sequence(a, atlas, style_how, style_ms);
    return 0;
  }
#endif
#if SS_RUNS_MESHES
  std::optional<ss::render::Renderer> renderer;  // one context for every mesh and view
  std::optional<ss::mesh::Mesh> mesh;
  std::string mesh_path;  // the mesh loaded now
  std::optional<ss::render::Camera> given_camera;  // --camera-matrix, for every mesh
  if (!a.camera_matrix.empty()) given_camera = read_camera(a.camera_matrix);
#endif
  ss::GBuffer gb;
#if SS_RUNS_MESHES
  std::optional<ss::render::NeighbourMotion> motion;  // for --dump, with --azimuth-step or --elevation-step
#endif
  // The background's sheet depends only on the style, the background and the size: it is made on
  // a thread of its own while the normal map loads and the synthesis runs (the paper texture is
  // most of what composing costs; on one thread, at the write), and kept for the next render of
  // that size.
  cv::Size sheet_size;
  std::shared_future<cv::Mat> sheet;
  std::vector<ss::apps::Job> done;
  std::vector<std::string> files;
  for (const ss::apps::Job& job : a.jobs) {
    // What this render loads: the style (the first render), a mesh when the batch reaches a new one,
    // the normal map once.
    const auto t_job = job.index == 0 ? t_start : Clock::now();
    ss::apps::Timings t;
    const auto t_load = Clock::now();
    const auto make_sheet = [&](cv::Size size) {
      if (sheet.valid() && size == sheet_size) return;
      sheet_size = size;
      sheet = std::async(ahead, [&atlas, &a, size] {
                return ss::synth::background_sheet(atlas, a.background, size);
              }).share();
    };
    if (job.mesh.empty() && gb.normals.empty()) {
      // The normal map's size from its header: the sheet is made while the map decodes.
      if (const std::optional<cv::Size> size = ss::image_size(a.normals)) make_sheet(*size);
      gb = gbuffer_ahead.get();
    }
#if SS_RUNS_MESHES
    if (!job.mesh.empty() && job.mesh != mesh_path) {
      mesh.reset();
      mesh = ss::mesh::load(job.mesh, a.load);
      mesh_path = job.mesh;
    }
#endif
    t.load = job.index == 0 ? ms(t_load0, Clock::now()) : ms(t_load, Clock::now());  // the first: with the style
    ss::throw_if_cancelled();
#if SS_RUNS_MESHES
    if (!job.mesh.empty()) {
      const auto t_render = Clock::now();
      if (!renderer) renderer.emplace();
      ss::render::CameraOptions cam = a.camera;
      cam.azimuth = job.azimuth;
      cam.elevation = job.elevation;
      if (given_camera) {
        gb = renderer->render(*mesh, *given_camera, o.band);
      } else if (!ss::apps::has_motion_steps(a.azimuth_step, a.elevation_step)) {
        gb = renderer->render(*mesh, cam, o.band);
      } else {  // the same G-buffer, with the surface map the motion is computed from
        ss::render::SurfaceMap surface;
        gb = renderer->render(*mesh, ss::render::frame(mesh->bounding_sphere(), cam), o.band, surface);
        motion = ss::render::motion_to_neighbours(*renderer, surface, *mesh, cam, a.azimuth_step, a.elevation_step);
      }
      t.render = ms(t_render, Clock::now());
    }
#endif

    make_sheet(gb.mask.size());
    ss::synth::Result res;
    if (a.full) {
#if SS_RUNS_ANALOGY
      ss::analogy::TerminalProgressBar bar(a.quiet);  // ends its line when it goes out of scope
      res = ss::analogy::synthesize(atlas, gb, o, a.analogy, bar.callback());
#endif
    } else {
      // The initial image only for --dump (envmap.png): without it the default mode skips the lit sphere.
      res = ss::synth::synthesize(atlas, gb, o, {.initial = !job.dump.empty()});
    }

    // write
    const auto t_write0 = Clock::now();
    ss::write_image(job.out, ss::synth::compose(res, gb.mask, atlas, a.background, sheet.get(), o.threads));
    files.push_back(job.out);
    if (!job.dump.empty()) {
      for (std::string& f : ss::apps::write_dump(job.dump, gb, res)) files.push_back(std::move(f));
#if SS_RUNS_MESHES
      if (motion) {
        const fs::path d(job.dump);
        for (const auto& [name, field] : {std::pair<const char*, const ss::motion::MotionField*>{ss::apps::kMotionNextFile, &motion->next},
                                          {ss::apps::kMotionPreviousFile, &motion->previous}}) {
          ss::motion::write_motion((d / name).string(), *field);
          files.push_back((d / name).string());
        }
      }
#endif
    }
    const auto t_end = Clock::now();
    t.write = ms(t_write0, t_end);
    t.total = ms(t_job, t_end);
    if (!job.stats.empty()) {
#if SS_RUNS_MESHES
      const ss::mesh::MeshReport* report = job.mesh.empty() ? nullptr : &mesh->report;
      const nlohmann::json j = ss::apps::stats_json(a, job, style_how, atlas, gb, res, t, report);
#elif SS_HAVE_RENDER && SS_HAVE_MESH  // the hand-over's normal-map renders
      const nlohmann::json j = ss::apps::stats_json(a, job, style_how, atlas, gb, res, t, nullptr);
#else
      const nlohmann::json j = ss::apps::stats_json(a, job, style_how, atlas, gb, res, t);
#endif
      ss::write_file_atomic(job.stats, j.dump(2) + "\n");
      files.push_back(job.stats);
    }
    done.push_back(job);
  }
  if (!a.manifest.empty()) ss::write_file_atomic(a.manifest, ss::apps::manifest_json(a, done, files).dump(2) + "\n");
  return 0;
}

// The heap in 2 MB pages where the kernel gives them on request (transparent huge pages in its
// "madvise" mode, Debian's default), and one arena, so that the threads' buffers (the G-buffer's,
// the sheet's) come from it too: an 800 px render from normal maps touches about 56 MB of fresh
// pages, 14-17 k faults of 4 KB, each zeroed on the way, the threads' faults contending for the
// process's memory map; 2 MB pages take a few dozen, and the process's CPU time falls by about a
// fifth. The heap grows at once by kHeapReserve (address space only: a page is backed when first
// touched), so that the range advised holds what a render allocates. Not in a program that draws
// meshes: the renderer's JIT compiler allocates from several threads at once and took twice as long
// on one arena, and with the large pages alone a turntable's CPU time varied by a third from run to
// run. Where the kernel has no such pages, nothing changes.
void heap_in_large_pages() {
  constexpr std::size_t kHeapReserve = std::size_t{128} << 20, kLargePage = std::size_t{2} << 20;
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_TOP_PAD, static_cast<int>(kHeapReserve));
  const auto end = [] { return reinterpret_cast<std::uintptr_t>(sbrk(0)); };
  const std::uintptr_t before = end();
  void* first = std::malloc(kLargePage);  // below the mmap threshold: from the heap, which grows
  const std::uintptr_t after = end();
  // Only a range the heap grew by here (another allocator, a sanitizer's, leaves it alone).
  const std::uintptr_t from = (before + kLargePage - 1) & ~(kLargePage - 1), to = after & ~(kLargePage - 1);
  if (first && after - before >= kHeapReserve && to > from) {
    madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
  }
  std::free(first);
}

}  // namespace

int main(int argc, char** argv) {
  // OpenCV's own warnings would break the one-line-on-stderr promise; our errors say what matters.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  // A render allocates and frees image buffers of a few MB, one after another. Kept in the heap
  // when freed (not unmapped), they serve the next ones without faulting in and zeroing fresh
  // pages: about a quarter of an 800 px render's page faults.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  if (!SS_RUNS_MESHES) heap_in_large_pages();
  std::signal(SIGINT, on_signal);  // first thing: a signal at any later moment is handled
  std::signal(SIGTERM, on_signal);
  const sigset_t caught = caught_signals();  // blocked when analogy_render handed over to this program
  sigprocmask(SIG_UNBLOCK, &caught, nullptr);
  return ss::run_app("analogy_render", [&] { return run(argc, argv); });
}
