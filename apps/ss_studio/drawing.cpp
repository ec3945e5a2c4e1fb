#include "drawing.hpp"

#include <cmath>

#include "ss/calib/surroundings.hpp"
#include "ss/core/check.hpp"

namespace ss::studio {

namespace calib = ss::calib;

namespace {

const calib::CalibOptions kOptions{};

// A result with no fitted points: what a drawing without a found sphere starts from.
calib::CalibResult guessed(const cv::Mat& rgb) {
  calib::CalibResult r;
  const double radius = 0.45 * std::min(rgb.cols, rgb.rows);
  r.ellipse = r.initial = calib::Ellipse::circle((rgb.cols - 1) / 2.0, (rgb.rows - 1) / 2.0, radius);
  r.fit.shape = "circle";
  r.image_size = rgb.size();
  r.atlas = calib::rectify(rgb, r.ellipse, kOptions.size, kOptions.margin);
  return r;
}

}  // namespace

Drawing calibrate_drawing(cv::Mat rgb) {
  Drawing d;
  d.rgb = std::move(rgb);
  try {
    d.result = calib::calibrate(d.rgb, kOptions);
    d.found = true;
  } catch (const calib::NoSphereError& e) {
    d.message = e.what();
    d.result = guessed(d.rgb);
  }
  d.fitted = d.result.ellipse;
  return d;
}

Drawing with_ellipse(const Drawing& d, const calib::Ellipse& in) {
  const calib::Ellipse e = in.normalised();
  const double diagonal = std::hypot(d.rgb.cols, d.rgb.rows);
  const bool finite = std::isfinite(e.cx) && std::isfinite(e.cy) && std::isfinite(e.a) && std::isfinite(e.b) &&
                      std::isfinite(e.angle_deg);
  ss::check_arg(finite, "ellipse", "not finite", "finite numbers");
  ss::check_arg(e.b >= 4 && e.a <= 2 * diagonal, "ellipse axes", std::to_string(e.a) + " x " + std::to_string(e.b),
                "semi-axes from 4 px to twice the drawing's diagonal");
  ss::check_arg(e.cx >= 0 && e.cy >= 0 && e.cx <= d.rgb.cols - 1 && e.cy <= d.rgb.rows - 1, "ellipse centre",
                std::to_string(e.cx) + ", " + std::to_string(e.cy), "a point inside the drawing");
  Drawing out = d;
  out.result.ellipse = e;
  out.result.atlas = calib::rectify(d.rgb, e, kOptions.size, kOptions.margin);
  // What lies around the sphere belongs to the rim: read it again around the corrected one.
  out.result.surroundings = calib::classify_surroundings(d.rgb, e, kOptions.size);
  out.result.atlas.surroundings = out.result.surroundings.surroundings;
  out.result.atlas.paper = out.result.surroundings.paper;
  out.result.atlas.background = out.result.surroundings.paper_colour;
  out.corrected = true;
  return out;
}

calib::Ellipse ellipse_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("ellipse: expected an object {cx, cy, a, b, angle_deg}");
  const auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw std::invalid_argument(std::string("ellipse.") + key + ": expected a number");
    return j[key].get<double>();
  };
  return {number("cx"), number("cy"), number("a"), number("b"), number("angle_deg")};
}

nlohmann::json drawing_json(const Drawing& d) {
  const StyleAtlas& atlas = d.result.atlas;
  return {{"width", d.rgb.cols},
          {"height", d.rgb.rows},
          {"ellipse", d.result.ellipse.to_json()},
          {"fitted", d.fitted.to_json()},
          {"found", d.found},
          {"corrected", d.corrected},
          {"message", d.message},
          {"fit", {{"shape", d.result.fit.shape}, {"rms_px", d.result.fit.rms_px}, {"inliers", d.result.fit.inliers},
                   {"points", d.result.fit.points}, {"support", d.result.support}}},
          {"atlas", {{"size", {atlas.rgb.cols, atlas.rgb.rows}}, {"center", {atlas.center.x, atlas.center.y}},
                     {"radius", atlas.radius}, {"margin", atlas.margin}}}};
}

nlohmann::json drawing_provenance(const Drawing& d) {
  nlohmann::json j = calib::calibration_json(d.result, kOptions);
  j["studio"] = {{"found", d.found}, {"corrected", d.corrected}, {"fitted", d.fitted.to_json()}};
  return j;
}

}  // namespace ss::studio
