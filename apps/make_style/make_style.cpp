// make_style: draw a procedural style on a sphere and save it as a style atlas (PNG + JSON), and
// optionally the same style drawn on an analytic target (its ground truth) with the target's
// G-buffer. Flags carry the names of ss::procedural::StyleOptions and TargetOptions fields.
//
//   make_style --kind hatching --outline --seed 1 --out data/styles/pencil_hatching.json
//   make_style --kind stipple --out s.json --shape torus --rotation 60,0,20 --truth torus_truth.png
//   make_style --from data/styles/pencil_hatching.json --shape blob --truth blob_truth.png
//   make_style --from data/styles/pencil_hatching.json --seed 2 --shape blob --truth blob_floor.png
//
// Exit codes: 0 ok, 1 bad arguments, 2 bad input or output, 3 interrupted/other.
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/image_io.hpp"
#include "ss/procedural/procedural.hpp"

namespace {

void on_signal(int) {
  ss::remove_pending_temporaries_from_signal_handler();
  std::_Exit(3);
}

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

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  namespace sp = ss::procedural;
  CLI::App app{"Draw a procedural style on a sphere (a style atlas) and, optionally, on an analytic target."};

  std::string kind = "hatching", shading = "smooth", out, truth, target_normals, target_mask, shape = "sphere";
  std::uint64_t seed = 0;
  int size = 256, margin = 16;
  // Fields start unset; the kind's defaults (default_options) fill what is not given.
  std::vector<double> light, rotation, axes;
  std::vector<int> paper, ink;
  double scale = 0, grain_strength = 0, hatch_spacing = 0, hatch_angle = 0, hatch_width = 0, hatch_length = 0,
         hatch_jitter = 0, cross_threshold = 0, stipple_cell = 0, dot_radius = 0, wash_edge_px = 0,
         granulation = 0, outline_px = 0, ambient = 0;
  int toon_levels = 0;
  bool outline = false, no_cross_hatch = false;
  sp::TargetOptions target;

  std::string from;
  app.add_option("--out", out, "atlas JSON to write (the PNG is written beside it)");
  app.add_option("--from", from, "start from the options stored in this atlas JSON (its \"procedural\" field); flags override");
  app.add_option("--kind", kind, "grain, hatching, stipple, watercolor or outlined")->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  app.add_option("--size", size, "atlas image size, px")->capture_default_str();
  app.add_option("--margin", margin, "atlas margin beyond the rim, px (also the band drawn)")->capture_default_str();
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

  app.add_option("--truth", truth, "also draw the style on an analytic target and write it here (PNG)");
  app.add_option("--target_normals", target_normals, "write the target's normals (16-bit PNG, n*0.5+0.5)");
  app.add_option("--target_mask", target_mask, "write the target's mask (PNG)");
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }

  try {
    if (out.empty() && truth.empty() && target_normals.empty() && target_mask.empty()) {
      ss::fail_arg("--out", "''", "an atlas JSON to write (or --truth / --target_normals / --target_mask)");
    }
    sp::StyleOptions o = sp::default_options(sp::parse_style_kind(kind));
    if (!from.empty()) {
      const nlohmann::json j = ss::load_atlas_json(from);
      if (!j.contains("procedural")) ss::fail_input("atlas", from, "has no \"procedural\" field (not written by make_style)");
      try {
        o = sp::style_options_from_json(j["procedural"]);
      } catch (const std::invalid_argument& e) {
        ss::fail_input("atlas", from, e.what());
      }
    }
    if (!from.empty() && app.count("--kind")) o.kind = sp::parse_style_kind(kind);
    if (from.empty() || app.count("--seed")) o.seed = seed;
    if (from.empty() || app.count("--shading")) o.shading = sp::parse_shading(shading);
    if (!light.empty()) o.light = to_vec3(light, "light");
    if (!paper.empty()) o.paper = to_rgb(paper, "paper");
    if (!ink.empty()) o.ink = to_rgb(ink, "ink");
    if (*o_toon) o.toon_levels = toon_levels;
    if (*o_amb) o.ambient = ambient;
    if (*o_scale) o.scale = scale;
    if (*o_gs) o.grain_strength = grain_strength;
    if (*o_hs) o.hatch_spacing = hatch_spacing;
    if (*o_ha) o.hatch_angle = hatch_angle;
    if (*o_hw) o.hatch_width = hatch_width;
    if (*o_hl) o.hatch_length = hatch_length;
    if (*o_hj) o.hatch_jitter = hatch_jitter;
    if (*o_ct) o.cross_threshold = cross_threshold;
    if (*o_sc) o.stipple_cell = stipple_cell;
    if (*o_dr) o.dot_radius = dot_radius;
    if (*o_we) o.wash_edge_px = wash_edge_px;
    if (*o_gr) o.granulation = granulation;
    if (*o_op) o.outline_px = outline_px;
    if (no_cross_hatch) o.cross_hatch = false;
    if (outline) o.outline = true;
    o.check();
    target.shape = sp::parse_shape(shape);
    if (!axes.empty()) target.axes = to_vec3(axes, "axes");
    if (!rotation.empty()) target.rotation = to_vec3(rotation, "rotation");

    if (!out.empty()) {
      const ss::StyleAtlas atlas = sp::make_atlas(o, size, margin);
      nlohmann::json extra;
      extra["procedural"] = sp::to_json(o);
      extra["generator"] = "make_style (modules/procedural)";
      ss::save_atlas(out, atlas, extra);
    }

    if (!truth.empty() || !target_normals.empty() || !target_mask.empty()) {
      const ss::GBuffer gb = sp::analytic_target(target);
      if (!truth.empty()) ss::write_image(truth, sp::draw(gb, o));
      if (!target_normals.empty()) ss::write_image(target_normals, ss::encode_normals(gb, CV_16U));
      if (!target_mask.empty()) ss::write_image(target_mask, gb.mask);
    }
  } catch (const ss::InputError& e) {
    std::fprintf(stderr, "make_style: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "make_style: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_style: %s\n", e.what());
    return 3;
  }
  return 0;
}
