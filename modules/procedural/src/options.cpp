#include <cmath>
#include <string>

#include "ss/core/check.hpp"
#include "ss/procedural/style.hpp"

namespace ss::procedural {

namespace {

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

void StyleOptions::check() const {
  check_arg(std::isfinite(light[0]) && std::isfinite(light[1]) && std::isfinite(light[2]) && cv::norm(light) > 1e-9,
            "light", light, "a finite non-zero direction");
  check_arg(toon_levels >= 2 && toon_levels <= 16, "toon_levels", toon_levels, "2 to 16");
  check_arg(in(ambient, 0.0, 0.9), "ambient", ambient, "0 to 0.9");
  check_arg(in(scale, 0.25, 8.0), "scale", scale, "0.25 to 8");
  check_arg(in(grain_strength, 0.0, 2.0), "grain_strength", grain_strength, "0 to 2");
  check_arg(in(hatch_spacing, 2.0, 64.0), "hatch_spacing", hatch_spacing, "2 to 64 px");
  check_arg(std::isfinite(hatch_angle), "hatch_angle", hatch_angle, "a finite angle in degrees");
  check_arg(in(hatch_width, 0.3, 8.0), "hatch_width", hatch_width, "0.3 to 8 px");
  check_arg(in(hatch_length, 4.0, 1000.0), "hatch_length", hatch_length, "4 to 1000 px");
  check_arg(in(hatch_jitter, 0.0, hatch_spacing), "hatch_jitter", hatch_jitter, "0 to hatch_spacing px");
  check_arg(in(cross_threshold, 0.0, 1.0), "cross_threshold", cross_threshold, "0 to 1");
  check_arg(in(stipple_cell, 2.0, 64.0), "stipple_cell", stipple_cell, "2 to 64 px");
  check_arg(in(dot_radius, 0.3, stipple_cell), "dot_radius", dot_radius, "0.3 px to stipple_cell");
  check_arg(in(wash_edge_px, 0.0, 64.0), "wash_edge_px", wash_edge_px, "0 to 64 px");
  check_arg(in(granulation, 0.0, 2.0), "granulation", granulation, "0 to 2");
  check_arg(in(outline_px, 0.5, 32.0), "outline_px", outline_px, "0.5 to 32 px");
}

StyleOptions default_options(StyleKind kind) {
  StyleOptions o;
  o.kind = kind;
  switch (kind) {
    case StyleKind::Grain:
    case StyleKind::Outlined:
      o.ink = {52, 50, 58};
      break;
    case StyleKind::Hatching:
      o.ink = {46, 46, 56};
      break;
    case StyleKind::Stipple:
      o.paper = {250, 248, 240};
      o.ink = {24, 22, 30};
      break;
    case StyleKind::Watercolor:
      o.paper = {248, 245, 236};
      o.ink = {52, 100, 170};  // ultramarine-ish pigment at full density
      break;
  }
  return o;
}

std::string_view to_string(StyleKind k) {
  switch (k) {
    case StyleKind::Grain: return "grain";
    case StyleKind::Hatching: return "hatching";
    case StyleKind::Stipple: return "stipple";
    case StyleKind::Watercolor: return "watercolor";
    case StyleKind::Outlined: return "outlined";
  }
  return "?";
}

std::string_view to_string(Shading s) { return s == Shading::Toon ? "toon" : "smooth"; }

StyleKind parse_style_kind(std::string_view s, std::string_view field) {
  if (s == "grain") return StyleKind::Grain;
  if (s == "hatching") return StyleKind::Hatching;
  if (s == "stipple") return StyleKind::Stipple;
  if (s == "watercolor" || s == "watercolour") return StyleKind::Watercolor;
  if (s == "outlined") return StyleKind::Outlined;
  fail_arg(field, to_display(s), "one of grain, hatching, stipple, watercolor, outlined");
}

Shading parse_shading(std::string_view s, std::string_view field) {
  if (s == "smooth") return Shading::Smooth;
  if (s == "toon") return Shading::Toon;
  fail_arg(field, to_display(s), "smooth or toon");
}

nlohmann::json to_json(const StyleOptions& o) {
  const auto rgb = [](const cv::Vec3b& c) { return nlohmann::json::array({c[0], c[1], c[2]}); };
  return {{"kind", to_string(o.kind)},
          {"seed", o.seed},
          {"light", {o.light[0], o.light[1], o.light[2]}},
          {"shading", to_string(o.shading)},
          {"toon_levels", o.toon_levels},
          {"ambient", o.ambient},
          {"paper", rgb(o.paper)},
          {"ink", rgb(o.ink)},
          {"scale", o.scale},
          {"grain_strength", o.grain_strength},
          {"hatch_spacing", o.hatch_spacing},
          {"hatch_angle", o.hatch_angle},
          {"hatch_width", o.hatch_width},
          {"hatch_length", o.hatch_length},
          {"hatch_jitter", o.hatch_jitter},
          {"cross_hatch", o.cross_hatch},
          {"cross_threshold", o.cross_threshold},
          {"stipple_cell", o.stipple_cell},
          {"dot_radius", o.dot_radius},
          {"wash_edge_px", o.wash_edge_px},
          {"granulation", o.granulation},
          {"outline", o.has_outline()},
          {"outline_px", o.outline_px}};
}

}  // namespace ss::procedural
