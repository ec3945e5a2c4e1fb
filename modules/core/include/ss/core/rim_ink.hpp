// Whether a drawing's rim carries ink: an outline, or a dark band, just outside the drawn sphere's
// rim, where the silhouette pass copies an inner contour from (ss/core/inner_band.hpp). A drawing
// with no outline has bare paper there, and an inner contour drawn from it is a light gap cut into
// the farther part wherever the model passes in front of itself, which such a drawing never shows.
//
// Exact definitions (luminance 0.299 R + 0.587 G + 0.114 B, levels 0..255):
//  * Surroundings known (the calibration's sectors, ss/core/surroundings.hpp): the sectors decide,
//    having read each angle's band with the calibration's own ink rule. outline_share = the
//    outline sectors over the clean ones (0 without a clean one); inked when it is at least 0.5.
//    contrast is not measured (NaN).
//  * Surroundings not known (every angle clean): the profile p(d), for d from 1 px to reach_px
//    beyond the rim in steps of 0.5 px (the last step may be shorter, so that reach_px is
//    read), is the median over 360 rays (angle (k + 0.5) degrees, k = 0..359) of the atlas's
//    luminance read bilinearly (ss/core/bilinear.hpp) at center + (radius + d) (cos a, -sin a).
//    contrast = the paper's luminance (atlas.background) less the smallest p(d); inked when
//    contrast >= kRimInkContrast. outline_share is NaN. The first px is left out: the sphere's own
//    edge, smoothed across the rim, lies there (the bundled watercolour's is 63 levels dark on the
//    rim, 6 half a px out, 0 from 1 px out), and the calibration's ink ring must reach 1 px out too. A reach under
//    1 px reads nothing beyond that edge: not inked, contrast NaN.
#pragma once

#include "ss/core/atlas.hpp"

namespace ss {

// Levels darker than the paper that make ink, here and in the calibration's reading of an ink ring
// (the default of calib's SurroundingsOptions::min_ink_contrast), so that both draw the line in one
// place. The
// bundled styles' profiles (1 to 3.5 px out) lie far on either side: toon outlined 161, pencil
// hatching 169, watercolour 0.2, stipple 0.
inline constexpr double kRimInkContrast = 40;

struct RimInk {
  bool inked = false;
  double contrast = 0;       // levels (see above); NaN when the sectors decided
  double outline_share = 0;  // the sectors' share of outline; NaN when the surroundings are not known
};

// reach_px: how far beyond the rim the ink is looked for (the farthest copy an inner contour
// makes). Throws std::invalid_argument naming the argument unless 0 <= reach_px <= atlas.margin,
// or the atlas fails check().
RimInk rim_ink(const StyleAtlas& atlas, double reach_px);

}  // namespace ss
