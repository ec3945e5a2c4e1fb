// sphere_calibrate's command line as a function: never prints or exits (main.cpp and the fuzz
// target fuzz/targets/sphere_calibrate_args.cpp call it).
#pragma once

#include <string>

#include "ss/calib/calib.hpp"
#include "ss/core/exit_codes.hpp"

namespace ss::apps {

struct SphereCalibrateArgs {
  std::string scan, out = "atlas.json", overlay;
  std::string atlas_image;  // the PNG written beside --out: the same name with .png
  std::string paper_image;  // the paper sample written beside it: the same name with _paper.png
  std::string surroundings; // --surroundings as given: sectors overridden after the calibration ("" = none)
  ss::calib::CalibOptions calib;  // checked
};

// "cx,cy,r" or "cx,cy,r,tolerance" in scan pixels; throws std::invalid_argument otherwise.
ss::calib::Hint parse_hint(const std::string& s);

// The atlas PNG that goes with an atlas JSON: "styles/a.json" -> "styles/a.png"; and its paper
// sample: "styles/a_paper.png".
std::string atlas_image_path(const std::string& json);
std::string paper_image_path(const std::string& json);

// Refuses, before any work, an --out that does not end in .json, an --overlay that is not an image,
// a missing output folder and two outputs (the atlas PNG included) naming one file.
ss::ParsedArgs<SphereCalibrateArgs> parse_sphere_calibrate_args(int argc, const char* const* argv);

}  // namespace ss::apps
