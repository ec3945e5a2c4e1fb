// A drawing a session calibrates: the decoded image, the calibrator's fit and the ellipse in force
// (the fit, or the one the user dragged the handles to). The atlas is always rectify(image, the
// ellipse in force), so a hand correction and the atlas it gives stay one thing.
#pragma once

#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ss/calib/calibrate.hpp"

namespace ss::studio {

struct Drawing {
  cv::Mat rgb;                    // CV_8UC3
  ss::calib::CalibResult result;  // result.ellipse is the ellipse in force, result.atlas its atlas
  ss::calib::Ellipse fitted;      // what the calibrator found (or the first guess when it found none)
  bool found = false;             // the calibrator found a sphere
  bool corrected = false;         // the ellipse in force came from the user
  std::string message;            // why the calibrator found none ("" when found)
};

// Calibrates with the defaults (ss::calib::CalibOptions{}). When the calibrator finds no sphere,
// the drawing still opens, with a first guess (the circle inscribed in the image) for the user to
// drag into place, and the calibrator's reason in `message`.
Drawing calibrate_drawing(cv::Mat rgb);

// The same drawing with the user's ellipse: refuses (std::invalid_argument, one line) an ellipse
// that is not finite, whose axes are under 4 px or over twice the image's diagonal, or whose centre
// lies outside the image.
Drawing with_ellipse(const Drawing& d, const ss::calib::Ellipse& e);

// Reads {"cx", "cy", "a", "b", "angle_deg"} (numbers); throws std::invalid_argument naming a
// missing or non-numeric key.
ss::calib::Ellipse ellipse_from_json(const nlohmann::json& j);

// What the page shows: the image size, the ellipse in force and the fitted one, found, corrected,
// message, the fit's report and the atlas's disc.
nlohmann::json drawing_json(const Drawing& d);

// The atlas JSON's fields beyond the atlas (ss::calib::calibration_json, and whether the ellipse
// was corrected by hand).
nlohmann::json drawing_provenance(const Drawing& d);

}  // namespace ss::studio
