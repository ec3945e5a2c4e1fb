// The calibration, step by step (calibrate.hpp lists them): the rim read and refused or accepted
// (reading.cpp, over rank.cpp, outline.cpp, implied.cpp, refusals.cpp), the rectification
// (rectify.cpp). Also the colour evidence across a fitted rim, read through core's bilinear
// reader.
#include "ss/calib/calibrate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "internal.hpp"
#include "ss/core/bilinear.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

CalibResult calibrate(const cv::Mat& rgb8, const CalibOptions& opt) {
  opt.check();
  check_image(rgb8, "image", CV_8UC3);
  check_arg(rgb8.cols >= 32 && rgb8.rows >= 32, "image size", cv::Size(rgb8.cols, rgb8.rows), "at least 32x32 px");
  // A photographed sheet with its corners or a frame in view is fitted in its rectified view
  // (through_sheet.cpp); when no sphere is found there, the photo is calibrated as it is.
  std::optional<NoSphereError> in_sheet;
  if (auto res = detail::calibrate_through_sheet(rgb8, opt, in_sheet)) return std::move(*res);
  CalibResult res = detail::fit_rim(rgb8, opt, in_sheet);  // the candidates, the reading, the refusals (reading.cpp)
  res.atlas = rectify(rgb8, res.ellipse, opt.size, opt.margin);
  res.surroundings = classify_surroundings(rgb8, res.ellipse, opt.size);
  res.atlas.surroundings = res.surroundings.surroundings;
  res.atlas.paper = res.surroundings.paper;
  res.atlas.background = res.surroundings.paper_colour;
  return res;
}

namespace {

// The core reader, on a point kept 0.001 px inside the last pixel centre: a rim ray that leaves
// the image reads the last whole interval, as the evidence's bands were measured with.
cv::Vec3d bilinear(const cv::Mat& rgb8, cv::Point2d p) {
  const cv::Point2d q(std::clamp(p.x, 0.0, rgb8.cols - 1.001), std::clamp(p.y, 0.0, rgb8.rows - 1.001));
  return Bilinear(rgb8.cols, rgb8.rows, q).read_vec3d(rgb8);
}

}  // namespace

RimEvidence rim_evidence(const cv::Mat& rgb8, const Ellipse& e) {
  check_image(rgb8, "image", CV_8UC3);
  constexpr int kSectors = 32, kRaysPerSector = 8, kSamples = 8;
  // Bands in fractions of the ellipse's radius along each ray: two inside, two outside, the paper.
  constexpr double kBand[5] = {0.65, 0.80, 1.05, 1.20, 1.30};
  constexpr double kWidth = 0.15;
  RimEvidence ev;
  std::vector<std::array<cv::Vec3d, 4>> mean(kSectors);
  std::vector<double> across, control;
  std::vector<std::vector<cv::Vec3d>> far(kSectors);
  for (int s = 0; s < kSectors; ++s) {
    std::array<cv::Vec3d, 4> sum{};
    int n = 0;
    for (int k = 0; k < kRaysPerSector; ++k) {
      const double phi = 2 * std::numbers::pi * (s * kRaysPerSector + k + 0.5) / (kSectors * kRaysPerSector);
      const cv::Point2d u(std::cos(phi), std::sin(phi));
      const double rho = e.radius_along(phi);
      for (int j = 0; j < kSamples; ++j) {
        const double t = (j + 0.5) / kSamples * kWidth;
        for (int b = 0; b < 4; ++b) sum[b] += bilinear(rgb8, e.center() + (kBand[b] + t) * rho * u);
        far[s].push_back(bilinear(rgb8, e.center() + (kBand[4] + t) * rho * u));
        ++n;
      }
    }
    for (int b = 0; b < 4; ++b) mean[s][b] = sum[b] / n;
    across.push_back(cv::norm(mean[s][1] - mean[s][2]));
    control.push_back(std::max(cv::norm(mean[s][0] - mean[s][1]), cv::norm(mean[s][2] - mean[s][3])));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  ev.contrast = median(across);
  ev.control = median(control);
  ev.snr = ev.contrast / std::max(1.0, ev.control);
  // The paper near each sector: the per-channel median of the far ring over the sectors within
  // kPaperReach of it. A sector "spills" when the colour just outside the rim is much closer to the
  // inside's than that paper is. Local, because uneven light or a vignette moves the paper's tone
  // across the image by more than the threshold: a lit side drawn in the paper's own tone must not
  // read as the inside running on.
  constexpr int kPaperReach = 3;
  std::vector<cv::Vec3d> paper(kSectors);
  for (int s = 0; s < kSectors; ++s) {
    std::vector<cv::Vec3d> near;
    for (int d = -kPaperReach; d <= kPaperReach; ++d) {
      const auto& f = far[static_cast<std::size_t>((s + d + kSectors) % kSectors)];
      near.insert(near.end(), f.begin(), f.end());
    }
    for (int k = 0; k < 3; ++k) {
      std::vector<double> c;
      for (const auto& v : near) c.push_back(v[k]);
      paper[s][k] = median(c);
    }
  }
  std::vector<char> spill(kSectors, 0);
  for (int s = 0; s < kSectors; ++s) {
    const double to_paper = cv::norm(mean[s][1] - paper[s]);
    spill[s] = to_paper > 20 && cv::norm(mean[s][2] - mean[s][1]) < 0.35 * to_paper;
  }
  // A one-sector break does not split a run (a shadow's edge wavering across the band).
  std::vector<char> closed = spill;
  for (int s = 0; s < kSectors; ++s) {
    if (!spill[s] && spill[(s + kSectors - 1) % kSectors] && spill[(s + 1) % kSectors]) closed[s] = 1;
  }
  for (int s = 0; s < kSectors; ++s) {
    if (closed[s] && !closed[(s + kSectors - 1) % kSectors]) ++ev.spill_runs;
  }
  if (ev.spill_runs == 0 && closed[0]) ev.spill_runs = 1;  // every sector spills
  return ev;
}

}  // namespace ss::calib
