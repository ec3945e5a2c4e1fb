#include "cli.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include "ss/apps/command_line.hpp"
#include "ss/apps/outputs.hpp"

namespace ss::apps {

namespace {

cv::Vec3b to_rgb(const std::vector<double>& v, const char* flag) {
  for (double c : v) ss::check_arg(c >= 0 && c <= 255 && c == std::floor(c), flag, c, "whole numbers 0 to 255");
  return {static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]), static_cast<std::uint8_t>(v[2])};
}

AppInfo app_info() {
  AppInfo info;
  info.name = "make_style";
  info.summary = "Draw a procedural style on a sphere (a style atlas) and, optionally, on an analytic target.";
  info.usage = "make_style [--kind KIND | --from ATLAS.json] [style flags] [--out ATLAS.json] [--truth TRUTH.png] [target flags]";
  info.exit_codes = {ss::exit_code::ok, ss::exit_code::failure, ss::exit_code::usage, ss::exit_code::bad_input,
                     ss::exit_code::interrupted};
  info.examples = {"make_style --kind hatching --outline --seed 1 --out styles/pencil_hatching.json",
                   "make_style --from styles/pencil_hatching.json --target-shape blob --truth blob_truth.png "
                   "--target-mask blob_mask.png"};
  return info;
}

}  // namespace

ss::ParsedArgs<MakeStyleArgs> parse_make_style_args(int argc, const char* const* argv) {
  namespace sp = ss::procedural;
  MakeStyleArgs a;
  CommandLine cli(app_info());

  std::string kind = "hatching", shading = "smooth", shape = "sphere";
  std::uint64_t seed = 0;
  // Fields start unset; the kind's defaults (default_options) fill what is not given.
  std::vector<double> light, rotation, axes, paper, ink;
  double scale = 0, grain_strength = 0, hatch_spacing = 0, hatch_angle = 0, hatch_width = 0, hatch_length = 0,
         hatch_jitter = 0, cross_threshold = 0, stipple_cell = 0, dot_radius = 0, wash_edge_px = 0,
         granulation = 0, outline_px = 0, ambient = 0;
  int toon_levels = 0;
  bool outline = false, no_cross_hatch = false;
  sp::TargetOptions& target = a.target;

  cli.group("Input");
  cli.input("--from", a.from, "ATLAS.json", "start from the options stored in this atlas (its \"procedural\" field); flags override");
  cli.group("Style");
  cli.text("--kind", kind, "grain|hatching|stipple|watercolor|outlined", "the style", "hatching");
  cli.number("--seed", seed, "random seed");
  cli.number("--image-size", a.size, "the atlas image's side, px", {.min = 16, .max = 8192}, "16 to 8192 px");
  cli.number("--margin", a.margin, "atlas margin beyond the rim, px (also the band drawn)");
  cli.numbers("--light", light, 3, "X,Y,Z", "direction toward the light (camera space)");
  cli.text("--shading", shading, "smooth|toon", "shading", "smooth");
  cli.number("--toon-levels", toon_levels, "toon bands");
  cli.number("--ambient", ambient, "tone of the unlit side, 0..0.9");
  cli.numbers("--paper", paper, 3, "R,G,B", "paper colour");
  cli.numbers("--ink", ink, 3, "R,G,B", "ink / pigment colour");
  cli.number("--scale", scale, "texture size multiplier");
  cli.number("--grain-strength", grain_strength, "paper grain 0..2");
  cli.number("--hatch-spacing", hatch_spacing, "stroke spacing, px");
  cli.number("--hatch-angle", hatch_angle, "stroke angle, degrees");
  cli.number("--hatch-width", hatch_width, "stroke half-width, px");
  cli.number("--hatch-length", hatch_length, "stroke length, px");
  cli.number("--hatch-jitter", hatch_jitter, "stroke wobble, px");
  cli.flag("--no-cross-hatch", no_cross_hatch, "no second stroke layer in the darks");
  cli.number("--cross-threshold", cross_threshold, "darkness where cross strokes start");
  cli.number("--stipple-cell", stipple_cell, "stipple grid cell, px");
  cli.number("--dot-radius", dot_radius, "mean dot radius, px");
  cli.number("--wash-edge-px", wash_edge_px, "darkened wash rim, px");
  cli.number("--granulation", granulation, "watercolour granulation 0..2");
  cli.flag("--outline", outline, "draw an ink outline just outside the silhouette");
  cli.number("--outline-px", outline_px, "outline width, px");
  cli.group("Target (an analytic shape drawn in the style: its ground truth)");
  cli.text("--target-shape", shape, "sphere|ellipsoid|torus|capsule|blob", "target shape", "sphere");
  cli.number("--width", target.width, "target width, px");
  cli.number("--height", target.height, "target height, px");
  cli.number("--radius", target.radius, "target radius, px");
  cli.number("--minor-radius", target.minor_radius, "torus tube radius, px");
  cli.numbers("--axes", axes, 3, "A,B,C", "ellipsoid semi-axes, px");
  cli.number("--half-length", target.half_length, "capsule half length, px");
  cli.number("--smoothness", target.smoothness, "blob smooth-min radius, px");
  cli.numbers("--rotation", rotation, 3, "RX,RY,RZ", "target rotation, degrees");
  cli.number("--band", target.band, "target silhouette band, px");
  cli.group("Output");
  cli.output("--out", a.out, "ATLAS.json", "atlas JSON to write (its PNG, the same name .png, beside it)", {".json"});
  cli.output("--truth", a.truth, "TRUTH.png", "the style drawn on the target", {".png", ".jpg", ".jpeg", ".bmp", ".exr"});
  cli.output("--target-normals", a.target_normals, "NORMALS.png", "the target's normals (16-bit PNG, n*0.5+0.5)", {".png"});
  cli.output("--target-mask", a.target_mask, "MASK.png", "the target's mask", {".png", ".bmp"});

  // Names that mean something else in sphere_calibrate: refused here, pointing to the new names.
  cli.retired("--size", "--size is now --image-size here (the atlas image's side); sphere_calibrate's --size is the "
                        "atlas disc's diameter");
  cli.retired("--shape", "--shape is now --target-shape here (the target's shape); sphere_calibrate's --shape is the "
                         "outline model");
  return cli.parse<MakeStyleArgs>(argc, argv, [&] {
    if (a.out.empty() && a.truth.empty() && a.target_normals.empty() && a.target_mask.empty()) {
      ss::fail_arg("--out", "''", "an atlas JSON to write (or --truth / --target-normals / --target-mask)");
    }
    if (!a.out.empty()) {
      // The atlas PNG is written too: it must not be another output or --from.
      const std::string png = std::filesystem::path(a.out).replace_extension(".png").string();
      check_distinct({{"--out", a.out}, {"--out (its PNG)", png}, {"--truth", a.truth}, {"--target-normals", a.target_normals},
                      {"--target-mask", a.target_mask}},
                     {{"--from", a.from}});
    }
    ss::check_arg(a.margin >= 0 && a.margin <= 256 && 2 * a.margin + 8 <= a.size, "--margin", a.margin,
                  "0 to 256 px, leaving a disc of radius >= 3");
    const sp::StyleKind k = sp::parse_style_kind(kind, "--kind");
    const sp::Shading sh = sp::parse_shading(shading, "--shading");
    std::optional<cv::Vec3d> l;
    std::optional<cv::Vec3b> pp, ik;
    if (!light.empty()) l = cv::Vec3d(light[0], light[1], light[2]);
    if (!paper.empty()) pp = to_rgb(paper, "--paper");
    if (!ink.empty()) ik = to_rgb(ink, "--ink");
    const bool from = !a.from.empty();
    const bool kind_given = cli.given("--kind"), seed_given = cli.given("--seed"), shading_given = cli.given("--shading");
    const auto g = [&](const char* flag) { return cli.given(flag); };
    a.apply_flags = [=, toon = g("--toon-levels"), amb = g("--ambient"), sc = g("--scale"), gs = g("--grain-strength"),
                     hs = g("--hatch-spacing"), ha = g("--hatch-angle"), hw = g("--hatch-width"), hl = g("--hatch-length"),
                     hj = g("--hatch-jitter"), ct = g("--cross-threshold"), scell = g("--stipple-cell"),
                     dr = g("--dot-radius"), we = g("--wash-edge-px"), gr = g("--granulation"),
                     op = g("--outline-px")](sp::StyleOptions& o) {
      if (from && kind_given) o.kind = k;
      if (!from || seed_given) o.seed = seed;
      if (!from || shading_given) o.shading = sh;
      if (l) o.light = *l;
      if (pp) o.paper = *pp;
      if (ik) o.ink = *ik;
      if (toon) o.toon_levels = toon_levels;
      if (amb) o.ambient = ambient;
      if (sc) o.scale = scale;
      if (gs) o.grain_strength = grain_strength;
      if (hs) o.hatch_spacing = hatch_spacing;
      if (ha) o.hatch_angle = hatch_angle;
      if (hw) o.hatch_width = hatch_width;
      if (hl) o.hatch_length = hatch_length;
      if (hj) o.hatch_jitter = hatch_jitter;
      if (ct) o.cross_threshold = cross_threshold;
      if (scell) o.stipple_cell = stipple_cell;
      if (dr) o.dot_radius = dot_radius;
      if (we) o.wash_edge_px = wash_edge_px;
      if (gr) o.granulation = granulation;
      if (op) o.outline_px = outline_px;
      if (no_cross_hatch) o.cross_hatch = false;
      if (outline) o.outline = true;
    };
    if (!from) {
      a.style = sp::default_options(k);
      a.apply_flags(a.style);
      a.style.check();
    }
    target.shape = sp::parse_shape(shape, "--target-shape");
    if (!axes.empty()) target.axes = {axes[0], axes[1], axes[2]};
    if (!rotation.empty()) target.rotation = {rotation[0], rotation[1], rotation[2]};
    if (!a.truth.empty() || !a.target_normals.empty() || !a.target_mask.empty()) target.check();
    return std::move(a);
  });
}

}  // namespace ss::apps
