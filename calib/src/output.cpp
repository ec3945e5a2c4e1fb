// The calibration fields of the atlas JSON (the pictures for a person are in overlay.cpp).
#include "ss/calib/calibrate.hpp"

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
              {"rim", r.fit.rim},
              {"loss", std::string(to_string(opt.loss))},
              {"loss_scale_px", opt.loss_px},
              {"support", r.support},
              {"solver_report", r.fit.solver_report}};
  j["calibration"] = {{"size", opt.size},   {"shape", std::string(to_string(opt.shape))}, {"refine", opt.refine},
                      {"margin", opt.margin}, {"rays", opt.rays},  {"candidates", r.candidates}};
  if (opt.hint) {
    j["calibration"]["hint"] = {opt.hint->cx, opt.hint->cy, opt.hint->r};
    if (opt.hint->tolerance > 0) j["calibration"]["hint_tolerance_px"] = opt.hint->tolerance;
  }
  const Confidence& c = r.confidence;
  j["confidence"] = {{"value", c.value},
                     {"level", c.level},
                     {"support", c.support},
                     {"largest_gap_deg", c.largest_gap_deg},
                     {"rms_px", c.rms_px},
                     {"rim_snr", c.rim_snr},
                     {"rival", c.rival},
                     {"summary", c.line()}};
  nlohmann::json cands = nlohmann::json::array();
  for (const auto& k : r.examined) {
    cands.push_back({{"outline", k.outline.to_json()},
                     {"traced", k.traced},
                     {"score", k.score},
                     {"support", k.support},
                     {"rim_snr", k.rim_snr},
                     {"rank", k.rank},
                     {"chosen", k.chosen},
                     {"verdict", k.verdict}});
  }
  j["candidates"] = cands;
  if (r.sheet) {
    const SheetView& v = *r.sheet;
    nlohmann::json H = nlohmann::json::array(), quad = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) H.push_back({v.image_from_sheet(i, 0), v.image_from_sheet(i, 1), v.image_from_sheet(i, 2)});
    for (const auto& p : v.quad) quad.push_back({p.x, p.y});
    j["sheet"] = {{"source", v.source},
                  {"quad", quad},
                  {"image_from_sheet", H},
                  {"size", {v.size.width, v.size.height}},
                  {"focal_px", v.focal_px},
                  {"tilt_deg", v.tilt_deg},
                  {"ellipse", r.sheet_ellipse.to_json()}};
  }
  j["surroundings_found"] = surroundings_json(r.surroundings);
  j["source"] = {{"size", {r.image_size.width, r.image_size.height}}};
  if (!source_path.empty()) j["source"]["image"] = source_path;
  return j;
}

}  // namespace ss::calib
