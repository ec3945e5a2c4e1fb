// Procedural drawing styles with ground truth.
//
// A style is a deterministic function of (G-buffer, seed, options): tone comes from the normal
// (a light direction, smooth or toon shading) and texture lives in *screen space* at a fixed pixel
// scale. The same style can therefore be drawn on the sphere (to make a style atlas) and on any
// target G-buffer (to make that target's ground truth); on a target larger than the sphere the
// strokes, dots and grain keep their size in pixels, which is exactly what the lit-sphere image
// (the atlas stretched by normal) gets wrong.
//
// Drawing the same options with another seed gives the "floor" of the experiments: the same style,
// drawn again by a different hand.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"

namespace ss::procedural {

// grain:      paper grain multiplied into a smooth pencil tone (the simplest texture).
// hatching:   parallel pencil strokes whose density follows tone, with jitter, tapering, breaks,
//             and (cross_hatch) a second layer across them in the darks.
// stipple:    ink dots on a jittered grid; a dot is drawn where the tone at its centre is darker
//             than its own random threshold, so density follows tone.
// watercolor: a wash: layered pigment densities from tone, low-frequency blotches, granulation,
//             darkened edges at the silhouette, on grainy paper.
// outlined:   grain plus a drawn ink outline (outline is forced on for this kind).
enum class StyleKind { Grain, Hatching, Stipple, Watercolor, Outlined };

// smooth: tone = ambient + (1 - ambient) max(0, n.l); toon: the same quantised to toon_levels bands.
enum class Shading { Smooth, Toon };

struct StyleOptions {
  StyleKind kind = StyleKind::Hatching;
  std::uint64_t seed = 0;               // all texture randomness comes from ss::Rng(seed)
  cv::Vec3d light{-0.45, 0.55, 0.70};   // direction toward the light, camera space (normalised when drawn)
  Shading shading = Shading::Smooth;
  int toon_levels = 3;                  // bands of toon shading, 2..16
  double ambient = 0.1;                 // tone of the unlit side, 0..0.9 (1 = paper white)
  cv::Vec3b paper{246, 242, 232};       // RGB paper colour, also the background
  cv::Vec3b ink{40, 40, 48};            // RGB ink / graphite / pigment colour (watercolor: the pigment)
  double scale = 1.0;                   // multiplies every texture length below, 0.25..8

  // Paper grain (grain, hatching and watercolor; also the background of those styles).
  double grain_strength = 1.0;          // 0..2; 1 is a pencil on cartridge paper

  // Hatching, lengths in px at scale 1.
  double hatch_spacing = 5.0;           // distance between neighbouring stroke centres, 2..64
  double hatch_angle = 45.0;            // stroke direction in degrees, counter-clockwise from screen x
  double hatch_width = 0.8;             // stroke half-width (Gaussian profile), 0.3..8
  double hatch_length = 60.0;           // length of one stroke before a break, 4..1000
  double hatch_jitter = 0.6;            // lateral wobble of a stroke, 0..hatch_spacing
  bool cross_hatch = true;              // a second layer at hatch_angle + 90 in the darks
  double cross_threshold = 0.55;        // darkness (1 - tone) where cross strokes start, 0..1

  // Stipple, lengths in px at scale 1.
  double stipple_cell = 4.0;            // jittered-grid cell, one candidate dot per cell and layer, 2..64
  double dot_radius = 1.1;              // mean dot radius, 0.3..cell

  // Watercolor.
  double wash_edge_px = 3.0;            // width of the darkened rim inside the silhouette, 0..64
  double granulation = 1.0;             // 0..2

  // Outline, drawn in the band just outside the silhouette (GBuffer::band_distance).
  bool outline = false;                 // forced on for StyleKind::Outlined
  double outline_px = 2.5;              // mean outline width in px (not multiplied by scale), 0.5..32

  bool has_outline() const { return outline || kind == StyleKind::Outlined; }

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// Good-looking defaults per kind (colours and sizes); seed 0.
StyleOptions default_options(StyleKind kind);

std::string_view to_string(StyleKind k);
std::string_view to_string(Shading s);
// "grain", "hatching", "stipple", "watercolor" (also "watercolour"), "outlined"; throws
// std::invalid_argument naming `field` and listing the names otherwise.
StyleKind parse_style_kind(std::string_view s, std::string_view field = "kind");
Shading parse_shading(std::string_view s, std::string_view field = "shading");

// Every field, for provenance in atlas JSON files and experiment tables.
nlohmann::json to_json(const StyleOptions& o);
// The inverse (for example the "procedural" field that make_style writes into an atlas JSON, so
// that the ground truth of a bundled style can be drawn on any target). Missing fields keep the
// kind's defaults; unknown fields, wrong types and invalid values throw std::invalid_argument
// naming the field.
StyleOptions style_options_from_json(const nlohmann::json& j);

// Tone per pixel, CV_32FC1 in [0, 1] (1 = paper white) inside the mask, 1 outside.
cv::Mat tone(const GBuffer& gb, const StyleOptions& o);

// The style drawn on the G-buffer: CV_8UC3 RGB, the whole image (object, band, background).
// With an outline, the G-buffer needs its silhouette band computed, at least outline_px + 2 wide.
cv::Mat draw(const GBuffer& gb, const StyleOptions& o);

// An orthographic sphere of `radius` px centred at ((size-1)/2, (size-1)/2) of a
// size x size image, exact per-pixel normals, depth = radius - z, band computed.
GBuffer sphere_gbuffer(int size, double radius, int band = kDefaultBand);

// The style drawn on sphere_gbuffer(size, (size-1)/2 - margin, band = margin) as a StyleAtlas with
// exact centre and radius, background = paper.
StyleAtlas make_atlas(const StyleOptions& o, int size = 256, int margin = 16);

}  // namespace ss::procedural
