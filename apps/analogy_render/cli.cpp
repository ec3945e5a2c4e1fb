#include "cli.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "batch.hpp"
#include "ss/apps/command_line.hpp"
#include "ss/apps/motion_steps.hpp"
#include "ss/apps/outputs.hpp"
#include "ss/core/frame_pattern.hpp"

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

#if SS_HAVE_SEQUENCE
// The contradictions of a sequence's flags; the outputs' folders. Throws ss::UsageError.
void check_sequence(AnalogyRenderArgs& a, bool orbit_given) {
  const SequenceArgs& q = a.sequence;
  const int sources = (orbit_given ? 1 : 0) + (q.camera_path.empty() ? 0 : 1) + (q.mesh_sequence.empty() ? 0 : 1);
  if (sources == 0) throw ss::UsageError("--frames: give the motion too: --orbit DEG, --camera-path FILE.json or --mesh-sequence PATTERN");
  if (sources > 1) throw ss::UsageError("--orbit, --camera-path, --mesh-sequence: give one of them, not several");
  if (orbit_given && !q.frames) throw ss::UsageError("--orbit: give the number of frames with --frames N");
  if (!a.normals.empty()) throw ss::UsageError("--normals: a sequence renders a mesh (--mesh, or --mesh-sequence)");
  if (q.mesh_sequence.empty() && a.meshes.size() != 1) {
    throw ss::UsageError("--mesh: a sequence renders one mesh; " + std::to_string(a.meshes.size()) + " given");
  }
  if (!q.mesh_sequence.empty() && !a.meshes.empty()) throw ss::UsageError("--mesh and --mesh-sequence: give one of them, not both");
  if (a.azimuths.size() > 1 || a.elevations.size() > 1) throw ss::UsageError("--azimuth, --elevation: a sequence starts from one view");
  if (has_motion_steps(a.azimuth_step, a.elevation_step)) throw ss::UsageError("--azimuth-step/--elevation-step are for stills");
  if (a.full) throw ss::UsageError("--search " + std::string(ss::synth::to_string(a.synth.search)) + ": a sequence is drawn by the coherent, targeted or envmap search");
  if (!q.video.empty() && a.background.kind == ss::synth::Background::Kind::Transparent) {
    throw ss::UsageError("--video: an MP4 has no alpha; use --background paper or a colour");
  }
  if (!q.video.empty() && a.background.bit_depth != 8) {
    throw ss::UsageError("--video: an MP4's frames are 8-bit; leave --bit-depth at 8");
  }
  if (!ss::FramePattern::is_pattern(a.out)) {
    throw ss::UsageError("--out '" + a.out + "': a sequence writes one image a frame; give a printf pattern such as turn_%04d.png");
  }
  try {
    const ss::FramePattern pattern(a.out, "--out");
    check_output("--out", pattern.path(0), std::vector<std::string>{".png", ".jpg", ".jpeg", ".bmp", ".exr"});
  } catch (const std::invalid_argument& e) {
    throw ss::UsageError(e.what());
  }
  if (!a.dump.empty()) {
    if (!ss::FramePattern::is_pattern(a.dump)) {
      throw ss::UsageError("--dump '" + a.dump + "': a sequence dumps one folder a frame; give a printf pattern such as dump_%04d");
    }
    try {
      check_output_folder("--dump", ss::FramePattern(a.dump, "--dump").path(0));
    } catch (const std::invalid_argument& e) {
      throw ss::UsageError(e.what());
    }
  }
  if (!q.mesh_sequence.empty()) {
    try {
      const ss::FramePattern meshes(q.mesh_sequence, "--mesh-sequence");
    } catch (const std::invalid_argument& e) {
      throw ss::UsageError(e.what());
    }
  }
  if (!a.stats.empty()) check_output("--stats", a.stats, std::vector<std::string>{".json"});
  if (!a.manifest.empty()) check_output("--manifest", a.manifest, std::vector<std::string>{".json"});
}
#endif

}  // namespace

ss::ParsedArgs<AnalogyRenderArgs> parse_analogy_render_args(int argc, const char* const* argv) {
  AnalogyRenderArgs a;
  CommandLine cli(app_info());
  ss::synth::Options& o = a.synth;
  // The program uses every core unless told otherwise; the library's calls start no thread unless
  // asked (Options::threads = 1), so that a batch of one process a core stays on its cores.
  o.threads = 0;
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
  cli.input("--camera-matrix", a.camera_matrix, "FILE.json",
            "the camera as its view and projection matrices, and the image size (JSON, modules/render/README.md), "
            "instead of the camera flags and --fill");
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
      const int threads = o.threads;  // a preset is the search's settings; the threads are the program's
      o = ss::synth::preset(preset_flag);
      o.threads = threads;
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
#if SS_HAVE_SEQUENCE
  SequenceArgs& q = a.sequence;
  cli.group("Sequences (one call renders every frame; --out is then a printf pattern, turn_%04d.png)");
  cli.number("--frames", q.frames, "frames to render (with --orbit; a camera path or mesh sequence has its own count)",
             {.min = 1, .max = 1000000}, "a count from 1 to 1000000");
  cli.number("--orbit", q.orbit, "degrees the camera turns over the frames: frame i at --azimuth + i * DEG / N (360 loops)",
             {.min = -1e6, .max = 1e6}, "an angle in [-1e6, 1e6] degrees");
  cli.input("--camera-path", q.camera_path, "FILE.json", "keyframes of the camera (modules/render/README.md)");
  cli.text("--mesh-sequence", q.mesh_sequence, "PATTERN",
           "a printf pattern of mesh files, one a frame, the same vertex order (walk_%04d.obj)");
  cli.fields(ss::synth::option_fields(), o, ss::synth::kTemporalGroup);
  cli.output("--video", q.video, "FILE.mp4", "also an H.264 MP4 of the frames", {".mp4"}, false);
  cli.fields(ss::video::video_fields(), q.video_options);
#endif
  cli.group("Output");
  cli.output("--out", a.out, "OUT",
             "output image; in a batch a pattern of {mesh} (the file's stem), {azimuth}, {elevation}, {index}",
             {".png", ".jpg", ".jpeg", ".bmp", ".exr"}, true, true);
  cli.output("--stats", a.stats, "FILE.json", "JSON: parameters, seed, pixel counts, timings_ms (a pattern too)", {},
             false, true);
  cli.output("--dump", a.dump, "FOLDER", "folder for normals.png, mask.png, envmap.png, source.png, and with --azimuth-step or --elevation-step motion_next.exr and motion_prev.exr (a pattern too; for a sequence a printf pattern, a folder a frame with its motions)",
             {}, false, true);
  cli.output("--manifest", a.manifest, "FILE.json", "JSON list of every file this call wrote", {".json"}, false, true);
  cli.fields(ss::synth::output_fields(), a.output);
  cli.flag("--quiet", a.quiet, "no progress bar for full-* (none either when stderr is not a terminal)");

  return cli.parse<AnalogyRenderArgs>(argc, argv, [&] {
    if (a.meshes.empty() && a.normals.empty() && a.sequence.mesh_sequence.empty()) {
      throw ss::UsageError("one of --mesh or --normals is required (see --help)");
    }
    if (!a.meshes.empty() && !a.normals.empty()) throw ss::UsageError("--mesh and --normals: give one of them, not both");
    if (!a.mask.empty() && a.normals.empty()) throw ss::UsageError("--mask is the mask of --normals; --mesh makes its own");
    o.check();
    a.background = ss::synth::background_of(a.output, o.seed);  // the flags took only what check() takes
    const std::string out_ext = lower_extension(a.out);
    if (a.background.kind == ss::synth::Background::Kind::Transparent && (out_ext == ".jpg" || out_ext == ".jpeg")) {
      throw ss::UsageError("--background transparent: --out '" + a.out + "' is a JPEG, which has no alpha channel; write a .png");
    }
    if (a.output.bit_depth == 16 && out_ext != ".png") {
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
    if (!a.meshes.empty() || !a.sequence.mesh_sequence.empty()) {
      a.camera.check();
      a.load.check();
    } else if (a.azimuths.size() > 1 || a.elevations.size() > 1) {
      throw ss::UsageError("--azimuth, --elevation: several views need --mesh");
    }
    if (!a.camera_matrix.empty()) {
      if (a.meshes.empty()) throw ss::UsageError("--camera-matrix is the camera of a --mesh render");
      for (const auto& f : ss::render::camera_fields()) {
        const std::string flag = "--" + f.flag_name();
        if (cli.given(flag)) throw ss::UsageError(flag + ": --camera-matrix gives the whole camera; drop one of them");
      }
      if (has_motion_steps(a.azimuth_step, a.elevation_step)) {
        throw ss::UsageError("--azimuth-step/--elevation-step: the motion steps turn a framed camera, not --camera-matrix");
      }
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
#if SS_HAVE_SEQUENCE
    q.on = cli.given("--frames") || cli.given("--camera-path") || cli.given("--mesh-sequence");
    if (q.on) {
      check_sequence(a, cli.given("--orbit"));
      return std::move(a);
    }
    for (const char* flag : {"--orbit", "--video", "--fps"}) {
      if (cli.given(flag)) throw ss::UsageError(std::string(flag) + " is for sequences: give --frames N, --camera-path or --mesh-sequence");
    }
#endif
    plan_jobs(a);
    return std::move(a);
  });
}

}  // namespace ss::apps
