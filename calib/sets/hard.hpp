// The hard kinds of drawn sphere, seeded and with exact truth, beside the set of synthetic.hpp: rims
// that are only implied (hatching that stops short of the rim on the lit side, stipple whose rim is
// only where the dots stop, faint pencil lit from the upper left, a painted sphere whose lit side
// fades toward the paper), cast shadows, a table edge and a backdrop meeting the rim, and sheets
// photographed at up to 35 degrees of tilt with their corners or a drawn frame in view.
//
// The truth is exact: every mark of the sphere is clipped by the rim circle on the sheet (its
// coverage of each pixel), so the rim is where the marks would stop if they reached it; for a photo
// it is that circle's image through the camera's homography (Ellipse::transformed).
#pragma once

#include <cstdint>

#include "synthetic.hpp"

namespace ss::calib::sets {

struct HardOptions {
  int width = 720;            // image size, px
  int height = 540;
  bool jpeg = true;           // compress most cases (quality 60 to 92)
  double max_tilt_deg = 35;   // photos: the sheet's tilt is drawn from [10, max_tilt_deg]
};

// Case number `seed`: the style cycles with seed % 4 over HatchShort, Stipple, FaintPencil and
// TableFade, the mount with (seed / 4) % 3 over Scan, PhotoCorners and PhotoFrame; the rest
// (position, size, light, marks, shadow, camera, noise, JPEG quality) is drawn from the seed.
SynthCase make_hard_case(std::uint64_t seed, const HardOptions& options = {});

}  // namespace ss::calib::sets
