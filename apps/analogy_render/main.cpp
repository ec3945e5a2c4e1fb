// analogy_render: render a G-buffer (a mesh, or a normal map) in the style of a drawn sphere.
//
//   analogy_render --style STYLE (--mesh MESH | --normals N.png [--mask M.png]) --out OUT.png [flags]
//
// Exit codes: 0 ok, 1 other failure, 2 usage or bad flag values, 3 a bad input file, 5 interrupted
// (SIGINT or SIGTERM: the run stops at the next row, removes its temporaries and writes nothing; a
// second signal exits at once, still without leaving a temporary behind).
// Errors are one line on stderr, "analogy_render: <message>".
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "ss/core/core.hpp"
#include "ss/synth/synth.hpp"

#if SS_HAVE_RENDER && SS_HAVE_MESH
#include "ss/mesh/mesh.hpp"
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

class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::vector<double> parse_numbers(const std::string& s, std::size_t n, const char* flag) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError(std::string(flag) + " = '" + s + "': expected " + std::to_string(n) + " comma-separated numbers");
    }
  }
  if (v.size() != n) throw UsageError(std::string(flag) + " = '" + s + "': expected " + std::to_string(n) + " comma-separated numbers");
  return v;
}

// "paper", "transparent", "R,G,B" (0..255) or "#rrggbb".
struct Background {
  enum Kind { Paper, Transparent, Colour } kind = Paper;
  cv::Vec3b colour;
};

Background parse_background(const std::string& s) {
  Background b;
  if (s == "paper") return b;
  if (s == "transparent") {
    b.kind = Background::Transparent;
    return b;
  }
  b.kind = Background::Colour;
  const std::string expected = "paper, transparent, R,G,B (0 to 255) or #rrggbb";
  if (s.size() == 7 && s[0] == '#' && s.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos) {
    for (int c = 0; c < 3; ++c) b.colour[c] = static_cast<uchar>(std::stoi(s.substr(1 + 2 * c, 2), nullptr, 16));
    return b;
  }
  std::vector<double> v;
  try {
    v = parse_numbers(s, 3, "--background");
  } catch (const UsageError&) {
    throw UsageError("--background = '" + s + "': expected " + expected);
  }
  for (int c = 0; c < 3; ++c) {
    if (v[c] < 0 || v[c] > 255 || v[c] != std::floor(v[c])) throw UsageError("--background = '" + s + "': expected " + expected);
    b.colour[c] = static_cast<uchar>(v[c]);
  }
  return b;
}

bool ends_with_json(const std::string& p) {
  std::string ext = fs::path(p).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".json";
}

// STYLE: an atlas JSON, or a plain image with --disc, or a plain image whose disc the calibrator
// finds (inscribed in the image when this build has no calibrator).
ss::StyleAtlas load_style(const std::string& style, const std::string& disc, std::string& how) {
  if (ends_with_json(style)) {
    if (!disc.empty()) throw UsageError("--disc is for plain-image styles; '" + style + "' is an atlas JSON");
    how = "atlas";
    return ss::load_atlas(style);
  }
  const cv::Mat img = ss::load_rgb8(style);
  if (!disc.empty()) {
    const auto d = parse_numbers(disc, 3, "--disc");
    how = "disc";
    try {
      return ss::StyleAtlas::from_image(img, d[0], d[1], d[2], 16);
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

constexpr int kExitInterrupted = 5;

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
  CLI::App app{"Render a mesh or a normal map in the style of a drawn sphere (Style Spheres, Roy & Humphreys)."};
  std::string style, mesh_path, normals_path, mask_path, out, disc, dump, stats, background = "paper";
  ss::synth::Options o;
  std::string init = "envmap", search = "targeted", weighting = "gaussian", feature = "luminance", order = "scanline",
              silhouette = "on";
  app.add_option("--style", style, "atlas JSON (sphere_calibrate), or an image of a sphere")->required();
  app.add_option("--disc", disc, "cx,cy,r: the sphere's disc in the style image (pixel centres at integers)");
  auto* mesh_opt = app.add_option("--mesh", mesh_path, "mesh to render (obj, off, ply, stl, om)");
  auto* normals_opt = app.add_option("--normals", normals_path, "normal map (PNG n*0.5+0.5, or EXR)");
  app.add_option("--mask", mask_path, "object mask for --normals (non-zero = inside)")->needs(normals_opt);
  mesh_opt->excludes(normals_opt);
  app.add_option("--out", out, "output image (.png; written atomically)")->required();
  app.add_option("--dump", dump, "folder for normals.png, mask.png, envmap.png, source.png");
  app.add_option("--stats", stats, "JSON file: parameters, seed, pixel counts, timings_ms");
  app.add_option("--background", background, "paper (the atlas's), transparent, R,G,B or #rrggbb")->capture_default_str();
  app.add_option("--init", init, "envmap | noise")->capture_default_str();
  app.add_option("--search", search, "targeted | envmap | full-flann | full-exact")->capture_default_str();
  app.add_option("--window", o.window, "search window, atlas px (odd)")->capture_default_str();
  app.add_option("--patch", o.patch, "neighbourhood compared, px (odd)")->capture_default_str();
  app.add_option("--weighting", weighting, "gaussian | uniform")->capture_default_str();
  app.add_option("--sigma", o.sigma, "Gaussian sigma of the neighbourhood weights, px")->capture_default_str();
  app.add_option("--feature", feature, "luminance | rgb")->capture_default_str();
  app.add_option("--order", order, "scanline | random | interval")->capture_default_str();
  app.add_option("--interval", o.interval, "step of the interval order")->capture_default_str();
  app.add_option("--passes", o.passes, "sweeps over the object")->capture_default_str();
  app.add_option("--silhouette", silhouette, "on | off: the silhouette pass")->capture_default_str();
  app.add_option("--band", o.band, "silhouette band, px outside the object")->capture_default_str();
  app.add_option("--inset", o.inset, "normal-to-atlas scale, (0, 1]")->capture_default_str();
  app.add_option("--seed", o.seed, "seed for noise init and random order")->capture_default_str();
  app.add_option("--threads", o.threads, "threads, 0 = all cores (same output at any count)")->capture_default_str();
#if SS_HAVE_RENDER && SS_HAVE_MESH
  ss::render::CameraOptions cam;
  app.add_option("--width", cam.width, "image width for --mesh")->capture_default_str();
  app.add_option("--height", cam.height, "image height for --mesh")->capture_default_str();
  app.add_option("--azimuth", cam.azimuth, "camera azimuth, degrees")->capture_default_str();
  app.add_option("--elevation", cam.elevation, "camera elevation, degrees")->capture_default_str();
  app.add_option("--fov", cam.fov, "perspective field of view, degrees")->capture_default_str();
  app.add_flag("--ortho", cam.ortho, "orthographic camera");
#endif
#if SS_HAVE_ANALOGY
  ss::analogy::Options ao;
  app.add_option("--levels", ao.levels, "full-*: pyramid levels")->capture_default_str();
  app.add_option("--kappa", ao.kappa, "full-*: coherence parameter")->capture_default_str();
  app.add_option("--coarse_patch", ao.coarse_patch, "full-*: coarser level's neighbourhood, px (odd)")->capture_default_str();
  app.add_option("--flann_trees", ao.flann_trees, "full-flann: randomized kd-trees")->capture_default_str();
  app.add_option("--flann_checks", ao.flann_checks, "full-flann: leaves checked per query")->capture_default_str();
  app.add_option("--guide_weight", ao.guide_weight, "full-*: weight of the normals against luminance")->capture_default_str();
  app.add_flag("--remap_luminance", ao.remap_luminance, "full-*: Hertzmann's luminance remapping of the atlas");
  bool quiet = false;
  app.add_flag("--quiet", quiet, "full-*: no progress bar (none either when stderr is not a terminal)");
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  if (mesh_path.empty() && normals_path.empty()) throw UsageError("one of --mesh or --normals is required");
  try {
    o.init = ss::synth::parse_init(init, "--init");
    o.search = ss::synth::parse_search(search, "--search");
    o.weighting = ss::synth::parse_weighting(weighting, "--weighting");
    o.feature = ss::synth::parse_feature(feature, "--feature");
    o.order = ss::synth::parse_order(order, "--order");
    if (silhouette != "on" && silhouette != "off") ss::fail_arg("--silhouette", ss::to_display(silhouette), "on | off");
    o.silhouette = silhouette == "on";
    o.check();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const Background bg = parse_background(background);
  // Refuse an output that cannot be written before doing the work, not after.
  for (const auto& [flag, path] : {std::pair<const char*, std::string>{"--out", out}, {"--stats", stats}}) {
    if (path.empty()) continue;
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) {
      throw UsageError(std::string(flag) + " '" + path + "': folder '" + parent.string() + "' does not exist");
    }
  }
  {
    std::string ext = fs::path(out).extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp" && ext != ".exr") {
      throw UsageError("--out '" + out + "': extension '" + ext + "': expected .png, .jpg, .bmp or .exr");
    }
  }
  const bool full = o.search == ss::synth::Search::FullFlann || o.search == ss::synth::Search::FullExact;
#if !SS_HAVE_ANALOGY
  if (full) throw UsageError("--search " + search + ": this build has no full-image analogies (modules/analogy)");
#endif
#if !(SS_HAVE_RENDER && SS_HAVE_MESH)
  if (!mesh_path.empty()) throw UsageError("--mesh: this build has no renderer (modules/render); use --normals");
#endif

  ss::throw_if_cancelled();  // a signal during start-up and parsing

  // load
  const auto t_load0 = Clock::now();
  std::string style_how;
  const ss::StyleAtlas atlas = load_style(style, disc, style_how);
  ss::GBuffer gb;
  double render_ms = 0;
#if SS_HAVE_RENDER && SS_HAVE_MESH
  std::optional<ss::mesh::Mesh> mesh;
  if (!mesh_path.empty()) mesh = ss::mesh::load(mesh_path);
#endif
  if (!normals_path.empty()) gb = ss::load_gbuffer(normals_path, mask_path, o.band);
  ss::throw_if_cancelled();
  const auto t_load1 = Clock::now();
#if SS_HAVE_RENDER && SS_HAVE_MESH
  if (mesh) {
    try {
      cam.check();
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    ss::render::Renderer renderer;
    gb = renderer.render(*mesh, cam, o.band);
    render_ms = ms(t_load1, Clock::now());
  }
#endif

  ss::synth::Result res;
  if (full) {
#if SS_HAVE_ANALOGY
    try {
      ao.check();
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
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
  }
  const auto t_end = Clock::now();

  if (!stats.empty()) {
    nlohmann::json p = {
        {"style", style}, {"style_disc", style_how}, {"out", out}, {"background", background},
        {"init", ss::synth::to_string(o.init)}, {"search", ss::synth::to_string(o.search)},
        {"window", o.window}, {"patch", o.patch}, {"weighting", ss::synth::to_string(o.weighting)},
        {"sigma", o.sigma}, {"feature", ss::synth::to_string(o.feature)}, {"order", ss::synth::to_string(o.order)},
        {"interval", o.interval}, {"passes", o.passes}, {"silhouette", o.silhouette ? "on" : "off"},
        {"band", o.band}, {"inset", o.inset}, {"threads", o.threads}};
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
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "analogy_render: " << e.what() << "\n";
    return 2;
  } catch (const ss::InputError& e) {
    std::cerr << "analogy_render: " << e.what() << "\n";
    return 3;
  } catch (const ss::Cancelled&) {
    std::cerr << "analogy_render: interrupted\n";
    return kExitInterrupted;
  } catch (const std::exception& e) {
    if (ss::cancelled()) {  // e.g. a write whose temporary the signal handler removed
      std::cerr << "analogy_render: interrupted\n";
      return kExitInterrupted;
    }
    std::cerr << "analogy_render: " << e.what() << "\n";
    return 1;
  }
}
