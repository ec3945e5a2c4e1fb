#include "cli.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>

#include "ss/apps/command_line.hpp"
#include "ss/apps/motion_steps.hpp"

namespace fs = std::filesystem;

namespace ss::apps {

namespace {

std::vector<double> parse_numbers(const std::string& s, std::size_t n, const char* flag) {
  const auto bad = [&] {
    return ss::UsageError(std::string(flag) + " = " + ss::to_display(s) + ": expected " + std::to_string(n) +
                          " comma-separated numbers");
  };
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(v.back())) throw bad();
    } catch (const std::exception&) {
      throw bad();
    }
  }
  if (v.size() != n) throw bad();
  return v;
}

std::string lower_extension(const std::string& p) {
  std::string ext = fs::path(p).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

Background parse_background(const std::string& s) {
  Background b;
  if (s == "paper") return b;
  if (s == "transparent") {
    b.kind = Background::Transparent;
    return b;
  }
  b.kind = Background::Colour;
  const auto bad = [&] {
    return ss::UsageError("--background = " + ss::to_display(s) + ": expected paper, transparent, R,G,B (0 to 255) or #rrggbb");
  };
  if (s.size() == 7 && s[0] == '#' && s.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos) {
    for (int c = 0; c < 3; ++c) b.colour[c] = static_cast<uchar>(std::stoi(s.substr(1 + 2 * c, 2), nullptr, 16));
    return b;
  }
  std::vector<double> v;
  try {
    v = parse_numbers(s, 3, "--background");
  } catch (const ss::UsageError&) {
    throw bad();
  }
  for (int c = 0; c < 3; ++c) {
    if (!(v[c] >= 0 && v[c] <= 255) || v[c] != std::floor(v[c])) throw bad();
    b.colour[c] = static_cast<uchar>(v[c]);
  }
  return b;
}

ss::ParsedArgs<AnalogyRenderArgs> parse_analogy_render_args(int argc, const char* const* argv) {
  AnalogyRenderArgs a;
  CLI::App app{"Render a mesh or a normal map in the style of a drawn sphere (Style Spheres, Roy & Humphreys)."};
  app.footer(ss::kExitCodesHelp);
  ss::synth::Options& o = a.synth;
  // --preset NAME sets every synthesis field first; the explicit flags then override it (wherever
  // they stand), so the preset is found before CLI11 binds the fields.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string name;
    if (arg == "--preset" && i + 1 < argc) name = argv[i + 1];
    else if (arg.rfind("--preset=", 0) == 0) name = arg.substr(9);
    else continue;
    try {
      o = ss::synth::preset(name);
    } catch (const std::invalid_argument& e) {
      return ss::ParsedArgs<AnalogyRenderArgs>::error(std::string("--") + ss::apps::one_line(e.what()));
    }
    a.preset = name;
  }
  a.search_text = std::string(ss::synth::to_string(o.search));
  std::string disc, init(ss::synth::to_string(o.init)), weighting(ss::synth::to_string(o.weighting)),
      feature(ss::synth::to_string(o.feature)), order(ss::synth::to_string(o.order)), silhouette = o.silhouette ? "on" : "off";
  std::string preset_flag;
  std::string coherence = o.coherence ? "on" : "off";
  app.add_option("--style", a.style, "atlas JSON (sphere_calibrate), or an image of a sphere")->required();
  app.add_option("--disc", disc, "cx,cy,r: the sphere's disc in the style image (pixel centres at integers)");
  app.add_flag("--allow-atlas-outside", a.allow_atlas_outside,
               "let the atlas JSON name an image outside its own folder (refused otherwise)");
  auto* mesh_opt = app.add_option("--mesh", a.mesh, "mesh to render (obj, off, ply, stl, om, gltf, glb, fbx, dae)");
  auto* normals_opt = app.add_option("--normals", a.normals, "normal map (PNG n*0.5+0.5, or EXR)");
  app.add_option("--mask", a.mask, "object mask for --normals (non-zero = inside)")->needs(normals_opt);
  mesh_opt->excludes(normals_opt);
  app.add_option("--out", a.out, "output image (.png, .jpg, .bmp or .exr; written atomically)")->required();
  app.add_option("--dump", a.dump,
                 "folder for normals.png, mask.png, envmap.png, source.png (and motion_next.exr, motion_prev.exr "
                 "with --azimuth-step or --elevation-step)");
  app.add_option("--stats", a.stats, "JSON file: parameters, seed, pixel counts, timings_ms");
  app.add_option("--background", a.background_text, "paper (the atlas's), transparent, R,G,B or #rrggbb")->capture_default_str();
  app.add_option("--preset", preset_flag,
                 "coherent (the default) | paper (the paper's targeted search, window 5); flags override it");
  app.add_option("--init", init, "envmap | noise")->capture_default_str();
  app.add_option("--search", a.search_text, "coherent | targeted | envmap | full-flann | full-exact")->capture_default_str();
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
  // CLI11 would wrap a negative value into the unsigned seed (-1 -> 2^64 - 1): refuse it instead.
  app.add_option("--seed", o.seed, "seed for noise init and random order (0 or more)")
      ->check(CLI::Validator(
          [](std::string& v) { return !v.empty() && v.front() == '-' ? "expected 0 or more, not " + v : std::string(); },
          "0 or more"))
      ->capture_default_str();
  app.add_option("--threads", o.threads, "threads, 0 = all cores (same output at any count)")->capture_default_str();
  app.add_option("--tone_weight", o.tone_weight, "coherent: weight of the tone guide")->capture_default_str();
  app.add_option("--tone_sigma", o.tone_sigma, "coherent: blur of the tone guide, atlas px")->capture_default_str();
  app.add_option("--position_weight", o.position_weight, "coherent: weight of the distance to the normal's pixel")
      ->capture_default_str();
  app.add_option("--coherence", coherence, "on | off: coherent: Ashikhmin candidates")->capture_default_str();
  app.add_option("--coherence_factor", o.coherence_factor, "coherent: factor on a coherence candidate's score")
      ->capture_default_str();
  app.add_option("--tone_feedback", o.tone_feedback, "coherent: weight holding the output's local mean to the tone")
      ->capture_default_str();
  app.add_option("--feedback_radius", o.feedback_radius, "coherent: half size of that local mean's box, px")
      ->capture_default_str();
  app.add_option("--feedback_sigma", o.feedback_sigma, "coherent: blur of the tone it is held to, atlas px")
      ->capture_default_str();
  app.add_option("--tone_inset", o.tone_inset, "coherent: normal-to-atlas scale at which the tone is read, (0, 1]")
      ->capture_default_str();
  app.add_option("--tone_balance", o.tone_balance,
                 "coherent: share of the finished box's mean tone error taken off the next target (0 = off)")
      ->capture_default_str();
  app.add_option("--rim_anchor", o.rim_anchor,
                 "coherent: px from the object's edge over which the window is moved out to the atlas rim (0 = off)")
      ->capture_default_str();
  app.add_option("--band_guide", o.band_guide,
                 "coherent: weight holding the outline band's copies to their distance outside the silhouette (0 = off)")
      ->capture_default_str();
  app.add_option("--tone_shift", o.tone_shift, "coherent: fraction of the tone difference added to copies, [0, 1]")
      ->capture_default_str();
  app.add_option("--shift_speed", o.shift_speed,
                 "coherent: atlas px per px above which copies take the target's tone (0 = off)")
      ->capture_default_str();
  app.add_option("--shift_speed_span", o.shift_speed_span, "coherent: speed over which that shift reaches 1")
      ->capture_default_str();
#if SS_HAVE_RENDER && SS_HAVE_MESH
  ss::render::CameraOptions& cam = a.camera;
  app.add_option("--width", cam.width, "image width for --mesh")->capture_default_str();
  app.add_option("--height", cam.height, "image height for --mesh")->capture_default_str();
  app.add_option("--azimuth", cam.azimuth, "camera azimuth, degrees")->capture_default_str();
  app.add_option("--elevation", cam.elevation, "camera elevation, degrees")->capture_default_str();
  app.add_option("--fov", cam.fov, "perspective field of view, degrees")->capture_default_str();
  app.add_flag("--ortho", cam.ortho, "orthographic camera");
  ss::apps::add_motion_step_flags(app, a.azimuth_step, a.elevation_step);
#endif
#if SS_HAVE_ANALOGY
  ss::analogy::Options& ao = a.analogy;
  app.add_option("--levels", ao.levels, "full-*: pyramid levels")->capture_default_str();
  app.add_option("--kappa", ao.kappa, "full-*: coherence parameter")->capture_default_str();
  app.add_option("--coarse_patch", ao.coarse_patch, "full-*: coarser level's neighbourhood, px (odd)")->capture_default_str();
  app.add_option("--flann_trees", ao.flann_trees, "full-flann: randomized kd-trees")->capture_default_str();
  app.add_option("--flann_checks", ao.flann_checks, "full-flann: leaves checked per query")->capture_default_str();
  app.add_option("--guide_weight", ao.guide_weight, "full-*: weight of the normals against luminance")->capture_default_str();
  app.add_flag("--remap_luminance", ao.remap_luminance, "full-*: Hertzmann's luminance remapping of the atlas");
  app.add_flag("--quiet", a.quiet, "full-*: no progress bar (none either when stderr is not a terminal)");
#endif
  return ss::apps::parse_command_line<AnalogyRenderArgs>(app, argc, argv, [&] {
    if (a.mesh.empty() && a.normals.empty()) throw ss::UsageError("one of --mesh or --normals is required");
    // CLI11 takes "" as given: an empty path is a usage error, not a file to fail on later.
    if (a.style.empty()) throw ss::UsageError("--style: an empty path");
    if (a.out.empty()) throw ss::UsageError("--out: an empty path");
    o.init = ss::synth::parse_init(init, "--init");
    o.search = ss::synth::parse_search(a.search_text, "--search");
    o.weighting = ss::synth::parse_weighting(weighting, "--weighting");
    o.feature = ss::synth::parse_feature(feature, "--feature");
    o.order = ss::synth::parse_order(order, "--order");
    if (silhouette != "on" && silhouette != "off") ss::fail_arg("--silhouette", ss::to_display(silhouette), "on | off");
    o.silhouette = silhouette == "on";
    if (coherence != "on" && coherence != "off") ss::fail_arg("--coherence", ss::to_display(coherence), "on | off");
    o.coherence = coherence == "on";
    o.check();
    a.background = parse_background(a.background_text);
    a.style_is_atlas = lower_extension(a.style) == ".json";
    if (!disc.empty()) {
      if (a.style_is_atlas) throw ss::UsageError("--disc is for plain-image styles; '" + a.style + "' is an atlas JSON");
      const auto d = parse_numbers(disc, 3, "--disc");
      if (!(d[2] > 0)) throw ss::UsageError("--disc = " + ss::to_display(disc) + ": expected a radius > 0");
      a.has_disc = true;
      a.disc_cx = d[0];
      a.disc_cy = d[1];
      a.disc_r = d[2];
    }
    if (a.allow_atlas_outside && !a.style_is_atlas) {
      throw ss::UsageError("--allow-atlas-outside is for atlas JSON styles; '" + a.style + "' is an image");
    }
    const std::string ext = lower_extension(a.out);
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp" && ext != ".exr") {
      throw ss::UsageError("--out '" + a.out + "': extension '" + ext + "': expected .png, .jpg, .bmp or .exr");
    }
    if (!a.stats.empty() && a.stats == a.out) throw ss::UsageError("--stats and --out name the same file '" + a.out + "'");
    a.full = o.search == ss::synth::Search::FullFlann || o.search == ss::synth::Search::FullExact;
#if SS_HAVE_ANALOGY
    a.analogy.check();
#else
    if (a.full) throw ss::UsageError("--search " + a.search_text + ": this build has no full-image analogies (modules/analogy)");
#endif
#if SS_HAVE_RENDER && SS_HAVE_MESH
    if (!a.mesh.empty()) a.camera.check();
    if (a.azimuth_step != 0 || a.elevation_step != 0) {
      if (a.mesh.empty() || a.dump.empty()) throw ss::UsageError("--azimuth-step/--elevation-step: the motion is written by --dump of a --mesh render");
      ss::apps::check_motion_steps(a.azimuth_step, a.elevation_step, a.camera.elevation);
    }
#else
    if (!a.mesh.empty()) throw ss::UsageError("--mesh: this build has no renderer (modules/render); use --normals");
#endif
    return std::move(a);
  });
}

}  // namespace ss::apps
