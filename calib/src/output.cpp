// What a calibration gives a person besides the atlas: the calibration fields of the atlas JSON,
// and the scan with the fit and its points drawn on it.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "ss/calib/calibrate.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

nlohmann::json calibration_json(const CalibResult& r, const CalibOptions& opt, const std::string& source_path) {
  nlohmann::json j;
  j["ellipse"] = r.ellipse.to_json();
  j["initial"] = r.initial.to_json();
  j["fit"] = {{"rms_px", r.fit.rms_px},
              {"initial_rms_px", r.fit.initial_rms_px},
              {"inliers", r.fit.inliers},
              {"points", r.fit.points},
              {"iterations", r.fit.iterations},
              {"initial_cost", r.fit.initial_cost},
              {"final_cost", r.fit.final_cost},
              {"refined", r.fit.refined},
              {"shape", r.fit.shape},
              {"loss", std::string(to_string(opt.loss))},
              {"loss_scale_px", opt.loss_px},
              {"support", r.support},
              {"solver_report", r.fit.solver_report}};
  j["calibration"] = {{"size", opt.size},   {"shape", std::string(to_string(opt.shape))}, {"refine", opt.refine},
                      {"margin", opt.margin}, {"rays", opt.rays},  {"candidates", r.candidates}};
  if (opt.hint) j["calibration"]["hint"] = {opt.hint->cx, opt.hint->cy, opt.hint->r};
  j["surroundings_found"] = surroundings_json(r.surroundings);
  j["source"] = {{"size", {r.image_size.width, r.image_size.height}}};
  if (!source_path.empty()) j["source"]["image"] = source_path;
  return j;
}

cv::Mat draw_overlay(const cv::Mat& rgb8, const CalibResult& r) {
  check_image(rgb8, "image", CV_8UC3);
  cv::Mat out = rgb8.clone();
  const int t = std::max(1, static_cast<int>(std::lround(std::min(out.cols, out.rows) / 500.0)));
  auto draw = [&](const Ellipse& e, cv::Scalar col, int thick) {
    constexpr int kShift = 4;
    const double k = 1 << kShift;
    cv::ellipse(out, cv::Point(static_cast<int>(std::lround(e.cx * k)), static_cast<int>(std::lround(e.cy * k))),
                cv::Size(static_cast<int>(std::lround(e.a * k)), static_cast<int>(std::lround(e.b * k))), e.angle_deg, 0,
                360, col, thick, cv::LINE_AA, kShift);
  };
  draw_surroundings(out, r.ellipse, r.surroundings);
  draw(r.initial, cv::Scalar(40, 90, 255), t);
  for (const auto& p : r.rejected) cv::circle(out, cv::Point(static_cast<int>(std::lround(p.p.x)), static_cast<int>(std::lround(p.p.y))), t + 1, cv::Scalar(255, 0, 0), cv::FILLED, cv::LINE_AA);
  for (const auto& p : r.used) cv::circle(out, cv::Point(static_cast<int>(std::lround(p.p.x)), static_cast<int>(std::lround(p.p.y))), t, cv::Scalar(255, 230, 0), cv::FILLED, cv::LINE_AA);
  draw(r.ellipse, cv::Scalar(0, 220, 0), t);
  const cv::Point c(static_cast<int>(std::lround(r.ellipse.cx)), static_cast<int>(std::lround(r.ellipse.cy)));
  cv::drawMarker(out, c, cv::Scalar(0, 220, 0), cv::MARKER_CROSS, 6 * t + 6, t);
  return out;
}

}  // namespace ss::calib
