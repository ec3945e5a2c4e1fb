// Seeded synthetic scans and photographs of drawn spheres with known outlines, for testing the
// calibration against the truth it must recover. Our own code; every number comes from the seed.
//
// A case is a sheet of paper (tinted, grainy, lit unevenly) with a sphere drawn in one of four
// styles, a cast shadow touching it, often a horizon or table line behind it, pencil marks and
// colour swatches elsewhere, then, for a "photo", the sheet seen through a homography (a tilt of
// the sheet), and finally sensor noise and JPEG compression.
//
// The truth is exact: the rim circle drawn on the sheet (for an outline, the middle of the line),
// mapped through the homography as a conic (Ellipse::transformed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/calib/ellipse.hpp"
#include "ss/core/rng.hpp"

namespace ss::calib::sets {

enum class Style {
  Shaded,       // coloured, smooth shading and a highlight, no outline
  InkOutline,   // flat toon tones with an ink outline centred on the rim
  Hatched,      // pencil hatching on paper: the lit side is almost the paper's colour
  Pale,         // soft tone whose lit side is within a few levels of the paper
  // The hard kinds (hard.hpp): rims that are only implied.
  HatchShort,   // pencil hatching that stops short of the rim on the lit side (bare paper there)
  Stipple,      // ink dots whose density follows the shading; the rim is only where the dots stop
  FaintPencil,  // faint graphite tone lit from the upper left, fading into the paper on the lit side
  TableFade,    // a painted sphere on a table: backdrop and table edge meeting the rim, a dark cast shadow, a lit side fading toward the paper
};
const char* to_string(Style s);

// How the sheet reached the image.
enum class Mount {
  Scan,          // flat: the image is the sheet
  Photo,         // photographed with a small tilt, the sheet's corners partly out of view, no frame
  PhotoCorners,  // photographed on a table with a tilt, the sheet's four corners in view
  PhotoFrame,    // photographed close with a tilt, the sheet's corners out of view, a frame drawn around the sphere in view
};
const char* to_string(Mount m);

struct SynthCase {
  cv::Mat rgb;               // CV_8UC3 RGB, as a scanner or phone would deliver it
  Ellipse truth;             // the rim in image px (normalised)
  Style style = Style::Shaded;
  Mount mount = Mount::Scan;
  bool photo() const { return mount != Mount::Scan; }  // sheet seen through a homography
  cv::Matx33d homography = cv::Matx33d::eye();  // sheet px -> image px
  Ellipse sheet_rim;         // the rim on the sheet (a circle), sheet px
  cv::Size sheet_size;       // the sheet, px
  // PhotoCorners: the sheet's corners (the outer edges of its corner pixels); PhotoFrame: the drawn
  // frame's corners (the middle of its line); image px, in the sheet's order top left, top right,
  // bottom right, bottom left. Empty otherwise.
  std::vector<cv::Point2d> quad;
  double tilt_deg = 0;       // angle between the sheet's normal and the camera's axis
  double implied_rim = 0;    // hard kinds: fraction of the rim with no marks just inside it (gone into the paper)
  double shadowed_rim = 0;   // hard kinds: fraction of the rim with the cast shadow just outside it
  int jpeg_quality = 0;      // 0: not compressed
  std::string describe() const;
};

struct SynthOptions {
  int width = 720;           // image size, px
  int height = 540;
  bool clutter = true;       // pencil marks and colour swatches away from the sphere
  bool shadow = true;        // a cast shadow touching the sphere
  bool jpeg = true;          // compress most cases (quality 60 to 92)
};

// Case number `seed`: the style cycles with seed % 4, photos are the cases with (seed / 4) odd, the
// rest (position, size, colours, light, tilt, clutter, noise, JPEG quality) is drawn from the seed.
SynthCase make_case(std::uint64_t seed, const SynthOptions& options = {});

// A float RGB sheet image (0-255) as a scanner or camera gives it: sensor noise, 8 bits, and most
// often (when `jpeg`) a JPEG round trip; jpeg_quality is set to the quality used, 0 for none.
cv::Mat as_scanned(const cv::Mat& img, Rng& rng, bool jpeg, int& jpeg_quality);

}  // namespace ss::calib::sets
