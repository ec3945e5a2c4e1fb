// analogy_render: render a G-buffer (a mesh, or a normal map) in the style of a drawn sphere.
//
//   analogy_render --style STYLE (--mesh MESH | --normals N.png [--mask M.png]) --out OUT.png [flags]
//
// Exit codes (ss/core/exit_codes.hpp, shared by all apps): 0 ok, 1 other failure, 2 bad or
// contradicting flags, 3 a bad input file, 5 interrupted (SIGINT or SIGTERM: the run stops at the
// next row, removes its temporaries and writes nothing; a second signal exits at once, still
// without leaving a temporary behind). The command line is parsed by cli.cpp.
// Errors are one line on stderr, "analogy_render: <message>".
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "cli.hpp"
#include "ss/core/core.hpp"
#include "ss/core/exit_codes.hpp"
#include "ss/synth/synth.hpp"

#if SS_HAVE_RENDER && SS_HAVE_MESH
#include "ss/mesh/mesh.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/renderer.hpp"
#endif
#if SS_HAVE_CALIB
#include "ss/calib/calibrate.hpp"
#endif
#if SS_HAVE_ANALOGY
#include "ss/analogy/analogy.hpp"
#endif

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

using ss::UsageError;
using ss::apps::AnalogyRenderArgs;
using ss::apps::Background;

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
#if SS_HAVE_CALIB
  how = "calibrated";
  try {
    return ss::calib::calibrate(img).atlas;
  } catch (const ss::InputError& e) {
    const std::string msg = e.what();
    if (msg.find(style) != std::string::npos) throw;
    ss::fail_input("style", style, msg);
  } catch (const std::invalid_argument& e) {  // e.g. too small to hold a sphere
    ss::fail_input("style", style, e.what());
  }
#else
  how = "inscribed";
  const double r = std::min(img.cols, img.rows) / 2.0;
  return ss::StyleAtlas::from_image(img, (img.cols - 1) / 2.0, (img.rows - 1) / 2.0, r, 16);
#endif
}

// Source map as 16-bit RGB: R = atlas x, G = atlas y, B = 65535 where the pixel was copied, else all 0.
cv::Mat encode_source(const cv::Mat& source) {
  cv::Mat out(source.size(), CV_16UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < source.rows; ++y)
    for (int x = 0; x < source.cols; ++x) {
      const cv::Vec2i s = source.at<cv::Vec2i>(y, x);
      if (s[0] >= 0) out.at<cv::Vec3w>(y, x) = {static_cast<ushort>(s[0]), static_cast<ushort>(s[1]), 65535};
    }
  return out;
}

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

int run(int argc, char** argv) {
  const auto t_start = Clock::now();
  const auto parsed = ss::apps::parse_analogy_render_args(argc, argv);
  if (!parsed.options) return ss::finish_parse("analogy_render", parsed);
  const AnalogyRenderArgs& a = *parsed.options;
  const ss::synth::Options& o = a.synth;
  const std::string &style = a.style, &mesh_path = a.mesh, &normals_path = a.normals, &mask_path = a.mask,
                    &out = a.out, &dump = a.dump, &stats = a.stats, &background = a.background_text;
  const Background& bg = a.background;
  const bool full = a.full;
#if SS_HAVE_RENDER && SS_HAVE_MESH
  const ss::render::CameraOptions& cam = a.camera;
#endif
#if SS_HAVE_ANALOGY
  const ss::analogy::Options& ao = a.analogy;
  const bool quiet = a.quiet;
#endif
  // Refuse an output that cannot be written before doing the work, not after.
  for (const auto& [flag, path] : {std::pair<const char*, std::string>{"--out", out}, {"--stats", stats}}) {
    if (path.empty()) continue;
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) {
      throw UsageError(std::string(flag) + " '" + path + "': folder '" + parent.string() + "' does not exist");
    }
  }

  ss::throw_if_cancelled();  // a signal during start-up and parsing

  // load
  const auto t_load0 = Clock::now();
  std::string style_how;
  const ss::StyleAtlas atlas = load_style(a, style_how);
  ss::GBuffer gb;
  double render_ms = 0;
#if SS_HAVE_RENDER && SS_HAVE_MESH
  std::optional<ss::render::NeighbourMotion> motion;  // for --dump, with --azimuth-step or --elevation-step
#endif
#if SS_HAVE_RENDER && SS_HAVE_MESH
  std::optional<ss::mesh::Mesh> mesh;
  if (!mesh_path.empty()) mesh = ss::mesh::load(mesh_path);
#endif
  if (!normals_path.empty()) gb = ss::load_gbuffer(normals_path, mask_path, o.band);
  ss::throw_if_cancelled();
  const auto t_load1 = Clock::now();
#if SS_HAVE_RENDER && SS_HAVE_MESH
  if (mesh) {
    ss::render::Renderer renderer;
    if (a.azimuth_step == 0 && a.elevation_step == 0) {
      gb = renderer.render(*mesh, cam, o.band);
    } else {  // the same G-buffer, with the surface map the motion is computed from
      ss::render::SurfaceMap surface;
      gb = renderer.render(*mesh, ss::render::frame(mesh->bounding_sphere(), cam), o.band, surface);
      motion = ss::render::motion_to_neighbours(renderer, surface, *mesh, cam, a.azimuth_step, a.elevation_step);
    }
    render_ms = ms(t_load1, Clock::now());
  }
#endif

  ss::synth::Result res;
  if (full) {
#if SS_HAVE_ANALOGY
    ss::analogy::TerminalProgressBar bar(quiet);  // ends its line when it goes out of scope
    res = ss::analogy::synthesize(atlas, gb, o, ao, bar.callback());
#endif
  } else {
    res = ss::synth::synthesize(atlas, gb, o);
  }

  // write
  const auto t_write0 = Clock::now();
  cv::Mat image;
  if (bg.kind == Background::Transparent) {
    std::vector<cv::Mat> ch;
    cv::split(res.rgb, ch);
    ch.push_back(res.coverage);
    cv::merge(ch, image);
  } else {
    image = res.rgb.clone();
    if (bg.kind == Background::Colour) image.setTo(cv::Scalar(bg.colour[0], bg.colour[1], bg.colour[2]), res.coverage == 0);
  }
  ss::write_image(out, image);
  if (!dump.empty()) {
    fs::create_directories(dump);
    const fs::path d(dump);
    ss::write_image((d / "normals.png").string(), ss::encode_normals(gb, CV_16U));
    ss::write_image((d / "mask.png").string(), gb.mask);
    ss::write_image((d / "envmap.png").string(), res.initial);
    ss::write_image((d / "source.png").string(), encode_source(res.source));
#if SS_HAVE_RENDER && SS_HAVE_MESH
    if (motion) {
      ss::motion::write_motion((d / "motion_next.exr").string(), motion->next);
      ss::motion::write_motion((d / "motion_prev.exr").string(), motion->previous);
    }
#endif
  }
  const auto t_end = Clock::now();

  if (!stats.empty()) {
    nlohmann::json p = {
        {"style", style}, {"style_disc", style_how}, {"out", out}, {"background", background},
        {"init", ss::synth::to_string(o.init)}, {"search", ss::synth::to_string(o.search)},
        {"window", o.window}, {"patch", o.patch}, {"weighting", ss::synth::to_string(o.weighting)},
        {"sigma", o.sigma}, {"feature", ss::synth::to_string(o.feature)}, {"order", ss::synth::to_string(o.order)},
        {"interval", o.interval}, {"passes", o.passes}, {"silhouette", o.silhouette ? "on" : "off"},
        {"band", o.band}, {"inset", o.inset}, {"threads", o.threads}, {"preset", a.preset}};
    if (o.search == ss::synth::Search::Coherent) {
      p["coherent"] = {{"tone_weight", o.tone_weight}, {"tone_sigma", o.tone_sigma},
                       {"position_weight", o.position_weight}, {"coherence", o.coherence ? "on" : "off"},
                       {"coherence_factor", o.coherence_factor}, {"tone_feedback", o.tone_feedback},
                       {"feedback_radius", o.feedback_radius}, {"feedback_sigma", o.feedback_sigma},
                       {"tone_inset", o.tone_inset}, {"tone_balance", o.tone_balance},
                       {"rim_anchor", o.rim_anchor}, {"band_guide", o.band_guide},
                       {"tone_shift", o.tone_shift}, {"shift_speed", o.shift_speed},
                       {"shift_speed_span", o.shift_speed_span}};
    }
    if (!mesh_path.empty()) p["mesh"] = mesh_path;
    if (!normals_path.empty()) p["normals"] = normals_path;
    if (!mask_path.empty()) p["mask"] = mask_path;
#if SS_HAVE_RENDER && SS_HAVE_MESH
    if (!mesh_path.empty()) {
      p["camera"] = {{"width", cam.width}, {"height", cam.height}, {"azimuth", cam.azimuth},
                     {"elevation", cam.elevation}, {"fov", cam.fov}, {"ortho", cam.ortho}};
    }
#endif
#if SS_HAVE_ANALOGY
    if (full) {
      p["analogy"] = {{"levels", ao.levels}, {"kappa", ao.kappa}, {"coarse_patch", ao.coarse_patch},
                      {"flann_trees", ao.flann_trees}, {"flann_checks", ao.flann_checks},
                      {"guide_weight", ao.guide_weight}, {"remap_luminance", ao.remap_luminance}};
    }
#endif
    nlohmann::json j = {
        {"parameters", p},
        {"seed", o.seed},
        {"atlas", {{"size", {atlas.rgb.cols, atlas.rgb.rows}}, {"center", {atlas.center.x, atlas.center.y}},
                   {"radius", atlas.radius}, {"margin", atlas.margin}}},
        {"pixels", {{"width", gb.size().width}, {"height", gb.size().height},
                    {"object", res.object_pixels}, {"band", res.band_pixels}}},
        {"timings_ms", {{"load", ms(t_load0, t_load1)}, {"render", render_ms}, {"init", res.init_ms},
                        {"synthesis", res.synthesis_ms}, {"silhouette", res.silhouette_ms},
                        {"write", ms(t_write0, t_end)}, {"total", ms(t_start, t_end)}}}};
    ss::write_file_atomic(stats, j.dump(2) + "\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // OpenCV's own warnings would break the one-line-on-stderr promise; our errors say what matters.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  std::signal(SIGINT, on_signal);  // first thing: a signal at any later moment is handled
  std::signal(SIGTERM, on_signal);
  return ss::run_app("analogy_render", [&] { return run(argc, argv); });
}
