// The calibration's options: the names of its shapes and losses, and CalibOptions::check().
#include <cmath>

#include "ss/calib/calibrate.hpp"

namespace ss::calib {

std::string_view to_string(Shape s) {
  switch (s) {
    case Shape::Auto: return "auto";
    case Shape::Circle: return "circle";
    case Shape::Ellipse: return "ellipse";
  }
  return "auto";
}

std::string_view to_string(Loss l) { return l == Loss::Huber ? "huber" : "cauchy"; }

Loss parse_loss(std::string_view s, std::string_view field) {
  if (s == "huber") return Loss::Huber;
  if (s == "cauchy") return Loss::Cauchy;
  fail_arg(field, to_display(s), "one of 'huber', 'cauchy'");
}

Shape parse_shape(std::string_view s, std::string_view field) {
  if (s == "auto") return Shape::Auto;
  if (s == "circle") return Shape::Circle;
  if (s == "ellipse") return Shape::Ellipse;
  fail_arg(field, to_display(s), "one of 'auto', 'circle', 'ellipse'");
}

void CalibOptions::check() const {
  check_arg(size >= 16 && size <= 8192, "size", size, "an atlas disc diameter from 16 to 8192 px");
  check_arg(margin >= kMinAtlasMargin && margin <= 1024, "margin", margin,
            "14 to 1024 px (the silhouette pass needs band 10 + window half 2 + patch half 2)");
  check_arg(rays >= 32 && rays <= 16384, "rays", rays, "32 to 16384");
  check_arg(std::isfinite(loss_px) && loss_px > 0 && loss_px <= 100, "loss_px", loss_px, "a scale in (0, 100] px");
  check_arg(final_window_frac >= 0 && final_window_frac <= 0.2, "final_window_frac", final_window_frac, "0 to 0.2");
  check_arg(std::isfinite(inlier_px) && inlier_px > 0 && inlier_px <= 100, "inlier_px", inlier_px, "(0, 100] px");
  check_arg(min_support > 0 && min_support <= 1, "min_support", min_support, "a fraction in (0, 1]");
  check_arg(ambiguity > 0 && ambiguity <= 1, "ambiguity", ambiguity, "a fraction in (0, 1]");
  check_arg(closed_support > 0 && closed_support <= 1, "closed_support", closed_support, "a fraction in (0, 1]");
  check_arg(min_region_contrast >= 0 && min_region_contrast <= 255, "min_region_contrast", min_region_contrast, "0 to 255 levels");
  check_arg(min_axis_ratio > 0 && min_axis_ratio <= 1, "min_axis_ratio", min_axis_ratio, "a fraction in (0, 1]");
  check_arg(min_radius_frac > 0 && min_radius_frac < 0.5, "min_radius_frac", min_radius_frac, "a fraction in (0, 0.5)");
  check_arg(std::isfinite(min_rim_snr) && min_rim_snr >= 0 && min_rim_snr <= 100, "min_rim_snr", min_rim_snr, "0 to 100");
  check_arg(std::isfinite(min_arc_bend) && min_arc_bend >= 0 && min_arc_bend <= 1, "min_arc_bend", min_arc_bend, "0 to 1");
  check_arg(max_spill_runs >= 0 && max_spill_runs <= 32, "max_spill_runs", max_spill_runs, "0 to 32");
  check_arg(max_iterations >= 1 && max_iterations <= 10000, "max_iterations", max_iterations, "1 to 10000");
  if (hint) {
    check_arg(std::isfinite(hint->cx) && std::isfinite(hint->cy) && std::isfinite(hint->r) && hint->r >= 4,
              "hint", cv::Vec3d(hint->cx, hint->cy, hint->r), "finite cx,cy,r with r >= 4 px");
    check_arg(std::isfinite(hint->tolerance) && hint->tolerance >= 0 && hint->tolerance < hint->r, "hint tolerance",
              hint->tolerance, "0 (the default) or a distance in px below the hinted radius");
  }
}

}  // namespace ss::calib
