// The hard kinds (calib/sets/hard.hpp) against the truth they were made from: the sheet's view found
// from its corners or a drawn frame at up to 35 degrees of tilt (its quad against the camera's, the
// rim a circle in it), the hard spheres found and fitted, and what a calibration reports besides
// the fit: the confidence, the diagnosis a refusal carries, the failure overlay, a hint's tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "hard.hpp"
#include "ss/calib/calibrate.hpp"
#include "synthetic.hpp"

namespace {

using ss::calib::CalibOptions;
using ss::calib::Ellipse;
namespace sets = ss::calib::sets;

double centre_error(const Ellipse& e, const Ellipse& t) { return std::hypot(e.cx - t.cx, e.cy - t.cy); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The photographed hard cases: seeds 4..11 (corners then frame, the four styles each) and the
// steepest of the first 60 (34 and 35 degrees).
const std::vector<std::uint64_t> kPhotos = {4, 5, 6, 7, 8, 9, 10, 11, 16, 57, 59};

TEST(SheetView, FoundFromCornersOrFrameUpTo35Degrees) {
  double steepest = 0;
  for (const auto seed : kPhotos) {
    const auto c = sets::make_hard_case(seed);
    SCOPED_TRACE(c.describe());
    ASSERT_EQ(c.quad.size(), 4u);
    const auto view = ss::calib::find_sheet(c.rgb);
    ASSERT_TRUE(view.has_value());
    EXPECT_EQ(view->source, c.mount == sets::Mount::PhotoCorners ? "sheet corners" : "drawn frame");
    // The corners where the camera put them (the sheet's outer edge, or the frame line's middle).
    for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(view->quad[k] - c.quad[k]), 1.0) << "corner " << k;
    // The rim, a circle on the sheet, is a circle again in the rectified view: the view undoes the
    // perspective up to a similarity (the view's own scale and the frame's inset).
    const Ellipse in_view = c.sheet_rim.transformed(view->image_from_sheet.inv() * c.homography).normalised();
    EXPECT_GT(in_view.b / in_view.a, 0.995);
    EXPECT_LT(std::abs(view->tilt_deg - c.tilt_deg), 3.0) << "tilt " << view->tilt_deg << " vs " << c.tilt_deg;
    steepest = std::max(steepest, c.tilt_deg);
  }
  EXPECT_GT(steepest, 34.0);
}

// A scan, and the existing set's photos (the sheet's corners partly out of view, no frame), have no
// sheet view: their calibration is as before.
TEST(SheetView, NoneOnScansOrSheetsRunningOutOfThePhoto) {
  for (const std::uint64_t seed : {0u, 1u, 4u, 5u, 6u, 7u}) {
    const auto c = sets::make_case(seed);
    EXPECT_FALSE(ss::calib::find_sheet(c.rgb).has_value()) << c.describe();
  }
  const auto hard_scan = sets::make_hard_case(0);
  EXPECT_FALSE(ss::calib::find_sheet(hard_scan.rgb).has_value()) << hard_scan.describe();
}

// A photographed sheet calibrates through its view: the JSON's homography is the view's, and the
// atlas's rim is a circle of the sheet (the photo's ellipse undone through the perspective).
TEST(SheetView, CalibrationRecordsTheHomography) {
  const auto c = sets::make_hard_case(7);  // table-fade, sheet corners, tilt 18
  const auto r = ss::calib::calibrate(c.rgb);
  ASSERT_TRUE(r.sheet.has_value());
  EXPECT_LT(centre_error(r.ellipse, c.truth), 0.5);
  const auto j = ss::calib::calibration_json(r, CalibOptions{});
  ASSERT_TRUE(j.contains("sheet"));
  EXPECT_EQ(j["sheet"]["source"].get<std::string>(), "sheet corners");
  ASSERT_EQ(j["sheet"]["image_from_sheet"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(j["sheet"]["image_from_sheet"][i][k].get<double>(), r.sheet->image_from_sheet(i, k));
  }
  // The sheet's rim, mapped through the recorded homography, is the reported ellipse.
  const Ellipse back = r.sheet_ellipse.transformed(r.sheet->image_from_sheet).normalised();
  EXPECT_LT(centre_error(back, r.ellipse), 1e-6);
  EXPECT_GT(r.sheet_ellipse.b / r.sheet_ellipse.a, 0.99);
}

// The hard spheres of seeds 0..11 (each style as a scan, on photographed corners and in a frame):
// found and fitted against their exact truth. The bounds hold today's figures with a margin (see
// calib/README.md for the whole set); the table-fade kind (shadows, backdrop and table edge at the
// rim) to the existing set's accuracy.
TEST(HardSet, FoundAndFittedAgainstTheTruth) {
  std::vector<double> centre;
  int found = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const auto c = sets::make_hard_case(seed);
    try {
      const auto r = ss::calib::calibrate(c.rgb);
      ++found;
      centre.push_back(centre_error(r.ellipse, c.truth));
      EXPECT_LT(centre.back(), 0.1 * c.truth.b) << c.describe();
      if (c.style == sets::Style::TableFade) {
        EXPECT_LT(centre.back(), 0.5) << c.describe();
      }
      EXPECT_GE(r.confidence.value, 0.0);
      EXPECT_LE(r.confidence.value, 1.0);
    } catch (const ss::calib::NoSphereError& e) {
      std::printf("not found: %s: %s\n", c.describe().c_str(), e.what());
    }
  }
  EXPECT_GE(found, 11);
  ASSERT_FALSE(centre.empty());
  std::printf("hard 0..11: found %d/12, centre median %.3f px\n", found, median(centre));
  EXPECT_LT(median(centre), 1.0);
}

// A refusal carries what was examined: every candidate with its verdict, the outcome; the failure
// overlay draws them on the scan with the legend below it.
TEST(Diagnosis, RefusalCarriesCandidatesAndTheOverlayShowsThem) {
  const auto c = sets::make_case(1);
  cv::Mat noise(240, 320, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
  try {
    ss::calib::calibrate(noise);
    FAIL() << "noise calibrated";
  } catch (const ss::calib::NoSphereError& e) {
    ASSERT_NE(e.diagnosis(), nullptr);
    const auto& d = *e.diagnosis();
    EXPECT_EQ(d.outcome, e.what());
    ASSERT_FALSE(d.candidates.empty());
    for (const auto& k : d.candidates) EXPECT_FALSE(k.verdict.empty());
    const cv::Mat ov = ss::calib::draw_failure_overlay(noise, d);
    EXPECT_EQ(ov.cols, noise.cols);
    EXPECT_GT(ov.rows, noise.rows);
  }
  // On success every candidate examined has a verdict too, exactly one of them chosen.
  const auto r = ss::calib::calibrate(c.rgb);
  ASSERT_FALSE(r.examined.empty());
  EXPECT_EQ(std::count_if(r.examined.begin(), r.examined.end(), [](const auto& k) { return k.chosen; }), 1);
  for (const auto& k : r.examined) EXPECT_FALSE(k.verdict.empty());
  EXPECT_EQ(r.confidence.level, "high") << r.confidence.line();
}

// A hint's tolerance: the fit within it is taken; a hint whose tolerance excludes the sphere is
// refused rather than moved onto it.
TEST(Hint, ToleranceKeepsTheFitNearTheHint) {
  const auto c = sets::make_case(0);
  CalibOptions opt;
  opt.hint = ss::calib::Hint{c.truth.cx + 3, c.truth.cy - 2, c.truth.a + 2, 8};
  const auto r = ss::calib::calibrate(c.rgb, opt);
  EXPECT_LT(centre_error(r.ellipse, c.truth), 0.5);
  opt.hint = ss::calib::Hint{c.truth.cx + 0.3 * c.truth.a, c.truth.cy, c.truth.a, 5};
  EXPECT_THROW(ss::calib::calibrate(c.rgb, opt), ss::calib::NoSphereError);
  opt.hint->tolerance = c.truth.a + 1;  // not below the radius
  EXPECT_THROW(opt.check(), std::invalid_argument);
}

}  // namespace
