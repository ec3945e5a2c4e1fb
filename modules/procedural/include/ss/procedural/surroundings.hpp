// What a real drawing has around its sphere, drawn onto a procedural atlas: a cast shadow on the
// table, the table's edge, a coloured backdrop. Only the atlas gets them (the ground truth of a
// target has none), so the experiments can measure how much of them the silhouette pass copies
// into the band around a model; the atlas carries their exact per-angle classification
// (ss/core/surroundings.hpp) and a clean sample of the paper.
#pragma once

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/surroundings.hpp"
#include "ss/procedural/style.hpp"

namespace ss::procedural {

// Angles as in ss/core/surroundings.hpp: of the rim normal, degrees counter-clockwise from +x with
// y up (270 = the bottom). Lengths in sphere radii unless they say px.
struct SurroundOptions {
  double shadow = 0;            // darkness of a cast shadow on the table, 0 (none) to 1 (the ink's)
  double shadow_angle = 240;    // direction from the sphere's centre along which it lies
  double shadow_length = 1.8;   // how far it reaches beyond its near end (0.8 r out), radii
  double shadow_width = 0.55;   // its half width across that direction, radii
  double table_edge = 0;        // darkness of the table's edge, a line across the sheet, 0 (none) to 1
  double table_height = 0.3;    // its height above the sphere's centre, radii (-1 to 1: it crosses the rim)
  double table_edge_px = 1.6;   // its width, px
  double backdrop = 0;          // strength of a coloured wash above the table's edge, 0 (none) to 1
  cv::Vec3b backdrop_colour{70, 110, 190};  // RGB of that wash at strength 1

  bool any() const { return shadow > 0 || table_edge > 0 || backdrop > 0; }
  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// The surroundings' share of each pixel of an image of `size` holding a sphere of `radius` px at
// `center` (what draw_surroundings blends in): CV_32FC3, per pixel (shadow, table edge, backdrop)
// coverage in [0, 1]. The sphere itself (inside the radius) has none.
cv::Mat surroundings_coverage(cv::Size size, cv::Point2d center, double radius, const SurroundOptions& s);

// Draws them onto `rgb` (the style drawn on `sphere`, a sphere G-buffer: outside the disc paper and
// the outline) and returns their exact classification in `sectors` sectors: a sector is
// shadow, table-edge or backdrop (the one that changes its pixels most) where any of them changes a
// pixel of its band (`reach` px outside the rim) by more than one level; else outline (with the
// style's outline_px) or paper. The shadow and the backdrop lie under the outline's ink, the
// table's edge under both.
Surroundings draw_surroundings(cv::Mat& rgb, const GBuffer& sphere, cv::Point2d center, double radius,
                               const StyleOptions& o, const SurroundOptions& s, int reach, int sectors = 72);

// make_atlas's atlas with the surroundings drawn around the sphere, their classification (the band
// the silhouette pass reads: margin px) and a `paper_px` square sample of the style's paper.
StyleAtlas make_atlas(const StyleOptions& o, const SurroundOptions& s, int size = 256, int margin = 16,
                      int paper_px = 96);

}  // namespace ss::procedural
