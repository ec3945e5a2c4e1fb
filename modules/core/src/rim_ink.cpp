#include "ss/core/rim_ink.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "ss/core/bilinear.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image.hpp"

namespace ss {

namespace {

constexpr int kRays = 360;
constexpr double kStep = 0.5;  // px between the profile's distances

// The median over the rays of the luminance d px beyond the rim.
double profile_at(const StyleAtlas& atlas, double d) {
  std::vector<double> v(kRays);
  const double r = atlas.radius + d;
  for (int k = 0; k < kRays; ++k) {
    const double a = (k + 0.5) * std::numbers::pi / 180;
    const cv::Point2d p(atlas.center.x + r * std::cos(a), atlas.center.y - r * std::sin(a));
    v[static_cast<std::size_t>(k)] = luminance(Bilinear(atlas.rgb.size(), p).read_vec3d(atlas.rgb));
  }
  const auto mid = v.begin() + kRays / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

RimInk rim_ink(const StyleAtlas& atlas, double reach_px) {
  atlas.check();
  check_arg(std::isfinite(reach_px) && reach_px >= 0 && reach_px <= atlas.margin, "reach_px", reach_px,
            "a distance from 0 px to the atlas's margin, " + std::to_string(atlas.margin) + " px");
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  RimInk out;
  const Surroundings& s = atlas.surroundings;
  if (s.known()) {
    int outline = 0;
    for (const RimSector& sector : s.sectors) outline += sector.kind == RimKind::Outline;
    const int clean = s.clean_count();
    out.outline_share = clean > 0 ? static_cast<double>(outline) / clean : 0.0;
    out.contrast = nan;
    out.inked = out.outline_share >= 0.5;
    return out;
  }
  out.outline_share = nan;
  if (reach_px < 1) {  // nothing beyond the sphere's own edge to read
    out.contrast = nan;
    return out;
  }
  double darkest = std::numeric_limits<double>::infinity();
  for (double d = 1;; d = std::min(reach_px, d + kStep)) {
    darkest = std::min(darkest, profile_at(atlas, d));
    if (d >= reach_px) break;
  }
  const cv::Vec3b bg = atlas.background;
  out.contrast = luminance(cv::Vec3d(bg[0], bg[1], bg[2])) - darkest;
  out.inked = out.contrast >= kRimInkContrast;
  return out;
}

}  // namespace ss
