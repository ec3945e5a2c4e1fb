#include "cli.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "ss/apps/command_line.hpp"

namespace ss::apps {

namespace {

cv::Vec3b to_rgb(const std::vector<int>& v, const char* name) {
  ss::check_arg(v.size() == 3, name, v.size(), "three values r,g,b");
  for (int c : v) ss::check_arg(c >= 0 && c <= 255, name, c, "0 to 255");
  return {static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]), static_cast<std::uint8_t>(v[2])};
}

cv::Vec3d to_vec3(const std::vector<double>& v, const char* name) {
  ss::check_arg(v.size() == 3, name, v.size(), "three values x,y,z");
  return {v[0], v[1], v[2]};
}

}  // namespace

ss::ParsedArgs<MakeStyleArgs> parse_make_style_args(int argc, const char* const* argv) {
  namespace sp = ss::procedural;
  MakeStyleArgs a;
  CLI::App app{"Draw a procedural style on a sphere (a style atlas) and, optionally, on an analytic target."};
  app.footer(ss::kExitCodesHelp);

  std::string kind = "hatching", shading = "smooth", shape = "sphere";
  std::uint64_t seed = 0;
  // Fields start unset; the kind's defaults (default_options) fill what is not given.
  std::vector<double> light, rotation, axes;
  std::vector<int> paper, ink;
  double scale = 0, grain_strength = 0, hatch_spacing = 0, hatch_angle = 0, hatch_width = 0, hatch_length = 0,
         hatch_jitter = 0, cross_threshold = 0, stipple_cell = 0, dot_radius = 0, wash_edge_px = 0,
         granulation = 0, outline_px = 0, ambient = 0;
  int toon_levels = 0;
  bool outline = false, no_cross_hatch = false;
  sp::TargetOptions& target = a.target;

  app.add_option("--out", a.out, "atlas JSON to write (the PNG is written beside it)");
  app.add_option("--from", a.from, "start from the options stored in this atlas JSON (its \"procedural\" field); flags override");
  app.add_option("--kind", kind, "grain, hatching, stipple, watercolor or outlined")->capture_default_str();
  // CLI11 would wrap a negative value into an unsigned seed (-1 -> 2^64 - 1): refuse it instead.
  app.add_option("--seed", seed, "random seed (0 or more)")->check(CLI::Validator(
          [](std::string& v) { return !v.empty() && v.front() == '-' ? "expected 0 or more, not " + v : std::string(); },
          "0 or more"))->capture_default_str();
  app.add_option("--size", a.size, "atlas image size, px")->capture_default_str();
  app.add_option("--margin", a.margin, "atlas margin beyond the rim, px (also the band drawn)")->capture_default_str();
  app.add_option("--light", light, "direction toward the light x,y,z (camera space)")->delimiter(',')->expected(3);
  app.add_option("--shading", shading, "smooth or toon")->capture_default_str();
  auto* o_toon = app.add_option("--toon_levels", toon_levels, "toon bands");
  auto* o_amb = app.add_option("--ambient", ambient, "tone of the unlit side, 0..0.9");
  app.add_option("--paper", paper, "paper colour r,g,b")->delimiter(',')->expected(3);
  app.add_option("--ink", ink, "ink / pigment colour r,g,b")->delimiter(',')->expected(3);
  auto* o_scale = app.add_option("--scale", scale, "texture size multiplier");
  auto* o_gs = app.add_option("--grain_strength", grain_strength, "paper grain 0..2");
  auto* o_hs = app.add_option("--hatch_spacing", hatch_spacing, "stroke spacing, px");
  auto* o_ha = app.add_option("--hatch_angle", hatch_angle, "stroke angle, degrees");
  auto* o_hw = app.add_option("--hatch_width", hatch_width, "stroke half-width, px");
  auto* o_hl = app.add_option("--hatch_length", hatch_length, "stroke length, px");
  auto* o_hj = app.add_option("--hatch_jitter", hatch_jitter, "stroke wobble, px");
  app.add_flag("--no_cross_hatch", no_cross_hatch, "no second stroke layer in the darks");
  auto* o_ct = app.add_option("--cross_threshold", cross_threshold, "darkness where cross strokes start");
  auto* o_sc = app.add_option("--stipple_cell", stipple_cell, "stipple grid cell, px");
  auto* o_dr = app.add_option("--dot_radius", dot_radius, "mean dot radius, px");
  auto* o_we = app.add_option("--wash_edge_px", wash_edge_px, "darkened wash rim, px");
  auto* o_gr = app.add_option("--granulation", granulation, "watercolour granulation 0..2");
  app.add_flag("--outline", outline, "draw an ink outline just outside the silhouette");
  auto* o_op = app.add_option("--outline_px", outline_px, "outline width, px");

  app.add_option("--truth", a.truth, "also draw the style on an analytic target and write it here (PNG)");
  app.add_option("--target_normals", a.target_normals, "write the target's normals (16-bit PNG, n*0.5+0.5)");
  app.add_option("--target_mask", a.target_mask, "write the target's mask (PNG)");
  app.add_option("--shape", shape, "target: sphere, ellipsoid, torus, capsule or blob")->capture_default_str();
  app.add_option("--width", target.width, "target width, px")->capture_default_str();
  app.add_option("--height", target.height, "target height, px")->capture_default_str();
  app.add_option("--radius", target.radius, "target radius, px")->capture_default_str();
  app.add_option("--minor_radius", target.minor_radius, "torus tube radius, px")->capture_default_str();
  app.add_option("--axes", axes, "ellipsoid semi-axes a,b,c, px")->delimiter(',')->expected(3);
  app.add_option("--half_length", target.half_length, "capsule half length, px")->capture_default_str();
  app.add_option("--smoothness", target.smoothness, "blob smooth-min radius, px")->capture_default_str();
  app.add_option("--rotation", rotation, "target rotation rx,ry,rz, degrees")->delimiter(',')->expected(3);
  app.add_option("--band", target.band, "target silhouette band, px")->capture_default_str();

  return ss::apps::parse_command_line<MakeStyleArgs>(app, argc, argv, [&] {
    if (a.out.empty() && a.truth.empty() && a.target_normals.empty() && a.target_mask.empty()) {
      ss::fail_arg("--out", "''", "an atlas JSON to write (or --truth / --target_normals / --target_mask)");
    }
    if (!a.out.empty() && !a.from.empty() && a.out == a.from) {
      throw ss::UsageError("--out and --from name the same file '" + a.out + "'");
    }
    ss::check_arg(a.size >= 16 && a.size <= 8192, "size", a.size, "16 to 8192 px");
    ss::check_arg(a.margin >= 0 && a.margin <= 256 && 2 * a.margin + 8 <= a.size, "margin", a.margin,
                  "0 to 256 px, leaving a disc of radius >= 3");
    const sp::StyleKind k = sp::parse_style_kind(kind);
    const sp::Shading sh = sp::parse_shading(shading);
    std::optional<cv::Vec3d> l;
    std::optional<cv::Vec3b> pp, ik;
    if (!light.empty()) l = to_vec3(light, "light");
    if (!paper.empty()) pp = to_rgb(paper, "paper");
    if (!ink.empty()) ik = to_rgb(ink, "ink");
    const bool from = !a.from.empty();
    const bool kind_given = app.count("--kind") > 0, seed_given = app.count("--seed") > 0,
               shading_given = app.count("--shading") > 0;
    const auto given = [](const CLI::Option* opt) { return opt->count() > 0; };
    a.apply_flags = [=, toon = given(o_toon), amb = given(o_amb), sc = given(o_scale), gs = given(o_gs),
                     hs = given(o_hs), ha = given(o_ha), hw = given(o_hw), hl = given(o_hl), hj = given(o_hj),
                     ct = given(o_ct), scell = given(o_sc), dr = given(o_dr), we = given(o_we),
                     gr = given(o_gr), op = given(o_op)](sp::StyleOptions& o) {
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
    target.shape = sp::parse_shape(shape);
    if (!axes.empty()) target.axes = to_vec3(axes, "axes");
    if (!rotation.empty()) target.rotation = to_vec3(rotation, "rotation");
    if (!a.truth.empty() || !a.target_normals.empty() || !a.target_mask.empty()) target.check();
    return std::move(a);
  });
}

}  // namespace ss::apps
