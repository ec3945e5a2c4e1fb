// A photographed sheet whose corners or drawn frame are in view (sheet.cpp finds them): the rim is
// read in the sheet's rectified view, so the fit and the atlas are not sheared by the perspective,
// and the result is mapped back to the scan through the view's homography.
#include <optional>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

// A hint given in scan px, in the sheet's view: its centre mapped, its radius and tolerance by the
// view's local scale there.
Hint hint_in_sheet(const Hint& h, const SheetView& v) {
  const cv::Point2d c = v.to_sheet({h.cx, h.cy});
  const double k = 0.5 * (cv::norm(v.to_sheet({h.cx + h.r, h.cy}) - c) + cv::norm(v.to_sheet({h.cx, h.cy + h.r}) - c)) / h.r;
  return {c.x, c.y, k * h.r, k * h.tolerance};
}

// A calibration made in a sheet's view, in the scan's terms: the curves and points mapped through
// the view's homography, the atlas resampled through it from the scan.
CalibResult to_scan(CalibResult res, const cv::Mat& rgb8, const SheetView& v, const CalibOptions& opt) {
  const cv::Matx33d& H = v.image_from_sheet;
  res.sheet = v;
  res.sheet_ellipse = res.ellipse;
  res.ellipse = res.ellipse.transformed(H).normalised();
  res.initial = res.initial.transformed(H).normalised();
  for (auto& p : res.used) p.p = v.to_image(p.p);
  for (auto& p : res.rejected) p.p = v.to_image(p.p);
  for (auto& c : res.examined) {
    c.outline = c.outline.transformed(H).normalised();
    for (auto& p : c.points) p = v.to_image(p);
  }
  res.image_size = rgb8.size();
  res.atlas = rectify(rgb8, res.sheet_ellipse, H, opt.size, opt.margin);
  return res;
}

void diagnosis_to_scan(CalibDiagnosis& d, const SheetView& v) {
  for (auto& c : d.candidates) {
    try {
      c.outline = c.outline.transformed(v.image_from_sheet).normalised();
    } catch (const std::invalid_argument&) {  // a candidate reaching the view's horizon: no ellipse in the scan
      c.outline = Ellipse{};
    }
    for (auto& p : c.points) p = v.to_image(p);
  }
}

}  // namespace

std::optional<CalibResult> calibrate_through_sheet(const cv::Mat& rgb8, const CalibOptions& opt,
                                                   std::optional<NoSphereError>& refusal) {
  if (!opt.find_sheet) return std::nullopt;
  const std::optional<SheetView> view = find_sheet(rgb8);
  if (!view) return std::nullopt;
  CalibOptions sheet_opt = opt;
  if (opt.hint) sheet_opt.hint = hint_in_sheet(*opt.hint, *view);
  CalibDiagnosis diag;
  try {
    return to_scan(read_rim(rectified_sheet(rgb8, *view), sheet_opt, diag), rgb8, *view, opt);
  } catch (const NoSphereError& e) {
    diagnosis_to_scan(diag, *view);
    // Its figures are the rectified view's px, and it says so.
    diag.outcome = std::string(e.what()) + " (in the view rectified from the " + view->source + ")";
    const std::string what = diag.outcome;
    refusal.emplace(what, std::make_shared<const CalibDiagnosis>(std::move(diag)));
  }
  return std::nullopt;
}

}  // namespace ss::calib::detail
