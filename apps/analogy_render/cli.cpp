#include "cli.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "batch.hpp"
#include "ss/apps/command_line.hpp"
#include "ss/apps/motion_steps.hpp"
#include "ss/apps/outputs.hpp"

#if SS_HAVE_RENDER && SS_HAVE_MESH
#include "ss/mesh/load_fields.hpp"
#include "ss/render/camera_fields.hpp"
#endif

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

AppInfo app_info() {
  AppInfo info;
  info.name = "analogy_render";
  info.summary = "Render a mesh or a normal map in the style of a drawn sphere (Style Spheres, Roy & Humphreys).";
  info.usage = "analogy_render --style STYLE (--mesh MESH... | --normals N.png [--mask M.png]) --out OUT [flags]";
  info.exit_codes = {ss::exit_code::ok, ss::exit_code::failure, ss::exit_code::usage, ss::exit_code::bad_input,
                     ss::exit_code::nothing_found, ss::exit_code::interrupted};
  info.examples = {
      "analogy_render --style data/styles/pencil_hatching.json --mesh data/meshes/bunny.obj --out bunny.png",
      "analogy_render --style drawing.json --mesh a.obj --mesh b.obj --azimuth 0,90,180 "
      "--out 'out/{mesh}_{azimuth}.png' --manifest out/manifest.json"};
  return info;
}

std::vector<double> values_of(const CommandLine& cli, std::string_view flag) {
  std::vector<double> v;
  for (const auto& x : cli.list(flag)) v.push_back(std::get<double>(x));
  return v;
}

}  // namespace

ss::synth::Background parse_background(const std::string& s) {
  try {
    return ss::synth::parse_background(s, "--background");
  } catch (const std::invalid_argument& e) {
    throw ss::UsageError(e.what());
  }
}

ss::ParsedArgs<AnalogyRenderArgs> parse_analogy_render_args(int argc, const char* const* argv) {
  AnalogyRenderArgs a;
  CommandLine cli(app_info());
  ss::synth::Options& o = a.synth;
  std::string disc, preset_flag;

  cli.group("Input");
  cli.input("--style", a.style, "STYLE", "atlas JSON (sphere_calibrate, make_style), or an image of a sphere", true);
  cli.text("--disc", disc, "CX,CY,R", "the sphere's disc in a plain-image style (pixel centres at integers)");
  cli.flag("--allow-atlas-outside", a.allow_atlas_outside, "let the atlas JSON name an image outside its own folder");
  cli.inputs("--mesh", a.meshes, "MESH", "mesh to render (obj, off, ply, stl, om, gltf, glb, fbx, dae)");
  cli.input("--normals", a.normals, "N.png", "normal map to render instead (PNG n*0.5+0.5, or EXR)");
  cli.input("--mask", a.mask, "M.png", "object mask for --normals (non-zero = inside)");
#if SS_HAVE_RENDER && SS_HAVE_MESH
  cli.group("Mesh (how it is read and framed)");
  cli.fields(ss::mesh::load_fields(), a.load);
  cli.fields(ss::render::camera_fields(), a.camera, ss::render::kMeshGroup);
  cli.group("Camera (for --mesh; several azimuths or elevations render one image each)");
  cli.fields(ss::render::camera_fields(), a.camera, ss::render::kCameraGroup, {"azimuth", "elevation"});
  add_motion_step_flags(cli, a.azimuth_step, a.elevation_step);
#endif
  cli.group("Style and search");
  cli.text("--preset", preset_flag, "coherent|paper",
           "every synthesis field at once: coherent (the default) or paper (the paper's targeted search, window "
           "5); the flags below override it");
  // The preset sets every synthesis field before the explicit flags (wherever they stand).
  cli.step([&] {
    if (!cli.given("--preset")) return;
    try {
      o = ss::synth::preset(preset_flag);
    } catch (const std::invalid_argument& e) {
      throw ss::UsageError(std::string("--") + e.what());
    }
    a.preset = preset_flag;
  });
  cli.fields(ss::synth::option_fields(), o, ss::synth::kSearchGroup);
  cli.group("Coherent-mode tuning (--search coherent)");
  cli.fields(ss::synth::option_fields(), o, ss::synth::kCoherentGroup);
#if SS_HAVE_ANALOGY
  cli.group("Full-image analogies (--search full-flann | full-exact)");
  cli.fields(ss::analogy::option_fields(), a.analogy);
#endif
  cli.group("Output");
  cli.output("--out", a.out, "OUT",
             "output image; in a batch a pattern of {mesh} (the file's stem), {azimuth}, {elevation}, {index}",
             {".png", ".jpg", ".jpeg", ".bmp", ".exr"}, true, true);
  cli.output("--stats", a.stats, "FILE.json", "JSON: parameters, seed, pixel counts, timings_ms (a pattern too)", {},
             false, true);
  cli.output("--dump", a.dump, "FOLDER", "folder for normals.png, mask.png, envmap.png, source.png, and with --azimuth-step or --elevation-step motion_next.exr and motion_prev.exr (a pattern too)",
             {}, false, true);
  cli.output("--manifest", a.manifest, "FILE.json", "JSON list of every file this call wrote", {".json"}, false, true);
  cli.text("--background", a.background_text, "paper|paper-flat|transparent|color:#rrggbb",
           "paper (the drawing's own paper, a texture from the atlas's sample), paper-flat (its colour), transparent "
           "(RGBA, the band's alpha its ink opacity), or a colour (#rrggbb and R,G,B are taken too); the band lies on "
           "it by its ink opacity",
           "paper");
  int bit_depth = 8;
  cli.number("--bit-depth", bit_depth, "bits per channel of a PNG output", {.min = 8, .max = 16}, "8 or 16");
  cli.flag("--quiet", a.quiet, "no progress bar for full-* (none either when stderr is not a terminal)");

  return cli.parse<AnalogyRenderArgs>(argc, argv, [&] {
    if (a.meshes.empty() && a.normals.empty()) throw ss::UsageError("one of --mesh or --normals is required (see --help)");
    if (!a.meshes.empty() && !a.normals.empty()) throw ss::UsageError("--mesh and --normals: give one of them, not both");
    if (!a.mask.empty() && a.normals.empty()) throw ss::UsageError("--mask is the mask of --normals; --mesh makes its own");
    o.check();
    a.background = parse_background(a.background_text);
    if (bit_depth != 8 && bit_depth != 16) throw ss::UsageError("--bit-depth = " + std::to_string(bit_depth) + ": expected 8 or 16");
    a.background.bit_depth = bit_depth;
    a.background.seed = o.seed;
    const std::string out_ext = lower_extension(a.out);
    if (a.background.kind == ss::synth::Background::Kind::Transparent && (out_ext == ".jpg" || out_ext == ".jpeg")) {
      throw ss::UsageError("--background transparent: --out '" + a.out + "' is a JPEG, which has no alpha channel; write a .png");
    }
    if (bit_depth == 16 && out_ext != ".png") {
      throw ss::UsageError("--bit-depth 16: --out '" + a.out + "' is not a PNG; 16 bits per channel are written as .png");
    }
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
    a.full = o.search == ss::synth::Search::FullFlann || o.search == ss::synth::Search::FullExact;
#if SS_HAVE_ANALOGY
    a.analogy.check();
#else
    if (a.full) throw ss::UsageError("--search " + std::string(ss::synth::to_string(o.search)) + ": this build has no full-image analogies (modules/analogy)");
#endif
#if SS_HAVE_RENDER && SS_HAVE_MESH
    a.azimuths = values_of(cli, "--azimuth");
    a.elevations = values_of(cli, "--elevation");
    if (!a.meshes.empty()) {
      a.camera.check();
      a.load.check();
    } else if (a.azimuths.size() > 1 || a.elevations.size() > 1) {
      throw ss::UsageError("--azimuth, --elevation: several views need --mesh");
    }
    if (has_motion_steps(a.azimuth_step, a.elevation_step)) {
      if (a.meshes.empty() || a.dump.empty()) {
        throw ss::UsageError("--azimuth-step/--elevation-step: the motion is written by --dump of a --mesh render");
      }
      for (const double e : a.elevations) check_motion_steps(a.elevation_step, e);
    }
#else
    if (!a.meshes.empty()) throw ss::UsageError("--mesh: this build has no renderer (modules/render); use --normals");
#endif
    plan_jobs(a);
    return std::move(a);
  });
}

}  // namespace ss::apps
