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

StyleOptions style_options_from_json(const nlohmann::json& j) {
  check_arg(j.is_object(), "style options", j.dump().substr(0, 40), "a JSON object");
  StyleOptions o = default_options(j.contains("kind") && j["kind"].is_string()
                                       ? parse_style_kind(j["kind"].get<std::string>())
                                       : StyleKind::Hatching);
  const auto number = [&](const std::string& key, double& out) {
    check_arg(j[key].is_number(), key, j[key].dump(), "a number");
    out = j[key].get<double>();
  };
  const auto colour = [&](const std::string& key, cv::Vec3b& out) {
    const auto& v = j[key];
    check_arg(v.is_array() && v.size() == 3, key, v.dump(), "[r, g, b]");
    for (int c = 0; c < 3; ++c) {
      check_arg(v[c].is_number_integer() && v[c].get<int>() >= 0 && v[c].get<int>() <= 255, key, v.dump(), "integers 0 to 255");
      out[c] = static_cast<std::uint8_t>(v[c].get<int>());
    }
  };
  for (const auto& [key, v] : j.items()) {
    if (key == "kind") {
      check_arg(v.is_string(), key, v.dump(), "a kind name");
    } else if (key == "seed") {
      check_arg(v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0), key, v.dump(), "a non-negative integer");
      o.seed = v.get<std::uint64_t>();
    } else if (key == "light") {
      check_arg(v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number(), key, v.dump(), "[x, y, z]");
      o.light = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
    } else if (key == "shading") {
      check_arg(v.is_string(), key, v.dump(), "smooth or toon");
      o.shading = parse_shading(v.get<std::string>());
    } else if (key == "toon_levels") {
      check_arg(v.is_number_integer(), key, v.dump(), "an integer");
      o.toon_levels = v.get<int>();
    } else if (key == "cross_hatch" || key == "outline") {
      check_arg(v.is_boolean(), key, v.dump(), "true or false");
      (key == "outline" ? o.outline : o.cross_hatch) = v.get<bool>();
    } else if (key == "paper") {
      colour(key, o.paper);
    } else if (key == "ink") {
      colour(key, o.ink);
    } else if (key == "ambient") number(key, o.ambient);
    else if (key == "scale") number(key, o.scale);
    else if (key == "grain_strength") number(key, o.grain_strength);
    else if (key == "hatch_spacing") number(key, o.hatch_spacing);
    else if (key == "hatch_angle") number(key, o.hatch_angle);
    else if (key == "hatch_width") number(key, o.hatch_width);
    else if (key == "hatch_length") number(key, o.hatch_length);
    else if (key == "hatch_jitter") number(key, o.hatch_jitter);
    else if (key == "cross_threshold") number(key, o.cross_threshold);
    else if (key == "stipple_cell") number(key, o.stipple_cell);
    else if (key == "dot_radius") number(key, o.dot_radius);
    else if (key == "wash_edge_px") number(key, o.wash_edge_px);
    else if (key == "granulation") number(key, o.granulation);
    else if (key == "outline_px") number(key, o.outline_px);
    else fail_arg(key, v.dump(), "a StyleOptions field (unknown field)");
  }
  o.check();
  return o;
}

}  // namespace ss::procedural
