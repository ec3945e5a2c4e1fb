// What lies around the drawn sphere (ss/core/surroundings.hpp): for each angle, whether the band
// just outside the fitted rim holds the drawing's outline (an ink ring, and its width), clean
// paper, or something else (a cast shadow, the table's edge, a backdrop, other marks); and a
// clean sample of the paper, for the output's background.
//
//   const SurroundingsReport s = classify_surroundings(scan, result.ellipse, options.size);
//   atlas.surroundings = s.surroundings;  atlas.paper = s.paper;  atlas.background = s.paper_colour;
//
// calibrate() does this; calib/README.md ("What lies around the sphere") has the definitions.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ss/calib/ellipse.hpp"
#include "ss/core/rim_ink.hpp"
#include "ss/core/surroundings.hpp"

namespace ss::calib {

struct SurroundingsOptions {
  int sectors = 72;             // equal sectors around the rim (5 degrees each)
  int rays_per_sector = 6;      // rays averaged in each
  double mode_tolerance = 12;   // Lab distance within which two sectors' colours beyond the rim are one paper
  double min_colour_tolerance = 10;   // a clean sector's colour lies within max(this, 3 x the paper sectors' median) of the paper
  double min_texture_tolerance = 12;  // ... and its luminance spread within max(this, 3 x the sectors' median spread)
  double min_ink_contrast = kRimInkContrast; // an ink ring is at least this many levels (0..255) darker than the paper
  int paper_px = 96;            // side of the paper sample, atlas px (smaller when no clean square that big fits)

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

struct SurroundingsReport {
  Surroundings surroundings;    // per sector (ss/core/surroundings.hpp's angles, in the atlas's frame)
  cv::Mat paper;                // CV_8UC3 RGB: the paper sample at the atlas's scale; empty if none fits
  cv::Rect paper_window;        // where it was taken, scan px (empty if none)
  cv::Vec3b paper_colour;       // RGB: the paper's colour, the median of the paper sectors' colours
  double colour_tolerance = 0;  // the thresholds the classification used
  double texture_tolerance = 0;
};

// Classifies the band around `e` (scan px, the fitted rim) in the frame of an atlas of disc diameter
// `size` (the band the silhouette pass reads is measured in atlas px). Throws std::invalid_argument
// for bad options or an unusable image.
SurroundingsReport classify_surroundings(const cv::Mat& rgb8, const Ellipse& e, int size,
                                         const SurroundingsOptions& options = {});

// The report's fields for the calibration JSON (the classification itself is the atlas's).
nlohmann::json surroundings_json(const SurroundingsReport& r);

// The overlay's layer: a ring around the fitted rim coloured by kind (outline magenta, paper white,
// shadow black, table-edge orange, backdrop cyan, marks grey, each edged in dark grey) and the
// paper sample's window in white.
void draw_surroundings(cv::Mat& overlay, const Ellipse& e, const SurroundingsReport& r);

}  // namespace ss::calib
