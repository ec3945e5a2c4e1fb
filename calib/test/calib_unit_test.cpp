// Unit tests of ss_calib: the ellipse / conic maths against plain formulas, the Ceres refinement
// against the OpenCV fit on noisy points with outliers, option refusals, "no sphere" and
// "ambiguous" refusals (and --hint resolving the latter), determinism, and the JSON fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ss/calib/calibrate.hpp"
#include "ss/core/atlas.hpp"
#include "ss_testing/temp_dir.hpp"
#include "synthetic.hpp"

namespace {

using ss::calib::CalibOptions;
using ss::calib::Ellipse;
constexpr double kPi = std::numbers::pi;

// Plain implicit value: (x'/a)^2 + (y'/b)^2 - 1 with x', y' the point in the ellipse's own frame.
double implicit(const Ellipse& e, cv::Point2d p) {
  const double th = e.angle_deg * kPi / 180, c = std::cos(th), s = std::sin(th);
  const double dx = p.x - e.cx, dy = p.y - e.cy;
  const double u = c * dx + s * dy, v = -s * dx + c * dy;
  return (u / e.a) * (u / e.a) + (v / e.b) * (v / e.b) - 1;
}

// Brute force: distance to the nearest of n points sampled uniformly in the parameter.
double brute_distance(const Ellipse& e, cv::Point2d p, int n = 200000) {
  double best = 1e300;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n, th = e.angle_deg * kPi / 180;
    const double x = e.a * std::cos(t), y = e.b * std::sin(t);
    const cv::Point2d q(e.cx + std::cos(th) * x - std::sin(th) * y, e.cy + std::sin(th) * x + std::cos(th) * y);
    best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
  }
  return best;
}

double angle_diff(double a, double b) {  // modulo 180
  double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

Ellipse random_ellipse(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  const double a = 20 + 200 * U(rng);
  const double b = a * (0.3 + 0.69 * U(rng));
  return {50 + 500 * U(rng), 50 + 400 * U(rng), a, b, 180 * U(rng)};
}

TEST(Ellipse, NormalisedSwapsAxesAndWrapsAngle) {
  const Ellipse e = Ellipse{10, 20, 30, 50, -100}.normalised();
  EXPECT_DOUBLE_EQ(e.a, 50);
  EXPECT_DOUBLE_EQ(e.b, 30);
  EXPECT_NEAR(e.angle_deg, 170, 1e-12);  // -100 + 90 = -10 -> 170
  for (double ang : {-720.0, -180.0, 0.0, 179.999, 180.0, 540.5}) {
    const Ellipse n = Ellipse{0, 0, 5, 3, ang}.normalised();
    EXPECT_GE(n.angle_deg, 0);
    EXPECT_LT(n.angle_deg, 180);
  }
  // OpenCV's RotatedRect: full axes, angle of the width.
  const Ellipse r = Ellipse::from_rotated_rect(cv::RotatedRect({5, 6}, {20, 60}, 30));
  EXPECT_DOUBLE_EQ(r.a, 30);
  EXPECT_DOUBLE_EQ(r.b, 10);
  EXPECT_NEAR(r.angle_deg, 120, 1e-9);
}

TEST(Ellipse, ConicRoundTripAndPointsOnCurve) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Ellipse e = random_ellipse(rng);
    const cv::Matx33d C = e.conic();
    for (int k = 0; k < 16; ++k) {
      const cv::Point2d p = e.point(2 * kPi * k / 16);
      EXPECT_NEAR(implicit(e, p), 0, 1e-9);
      const cv::Vec3d x(p.x, p.y, 1);
      EXPECT_NEAR(x.dot(C * x), 0, 1e-9);  // conic() is scaled like the implicit form
    }
    const Ellipse back = Ellipse::from_conic(C * 3.7);  // scale-free
    EXPECT_NEAR(back.cx, e.cx, 1e-7);
    EXPECT_NEAR(back.cy, e.cy, 1e-7);
    EXPECT_NEAR(back.a, e.a, 1e-7 * e.a);
    EXPECT_NEAR(back.b, e.b, 1e-7 * e.a);
    EXPECT_LT(angle_diff(back.angle_deg, e.angle_deg), 1e-6);
    // radius_along hits the curve.
    const double phi = 2 * kPi * i / 200.0;
    const cv::Point2d q = e.center() + e.radius_along(phi) * cv::Point2d(std::cos(phi), std::sin(phi));
    EXPECT_NEAR(implicit(e, q), 0, 1e-9);
  }
  EXPECT_THROW(Ellipse::from_conic(cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1)), std::invalid_argument);  // hyperbola
  EXPECT_THROW(Ellipse::from_conic(cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 0, 1)), std::invalid_argument);    // no real points
}

TEST(Ellipse, HomographyImageOfCircleMatchesMappedPoints) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 50; ++i) {
    const Ellipse c = Ellipse::circle(300 + 50 * U(rng), 250 + 50 * U(rng), 80 + 40 * U(rng));
    // A tilt: small projective terms, a rotation, scale and translation.
    const double th = 0.5 * U(rng);
    const cv::Matx33d H(std::cos(th) * 1.1, -std::sin(th), 20 * U(rng),  //
                        std::sin(th), std::cos(th) * 0.9, 20 * U(rng),   //
                        4e-4 * U(rng), 4e-4 * U(rng), 1);
    const Ellipse img = c.transformed(H);
    for (int k = 0; k < 90; ++k) {
      const cv::Point2d p = c.point(2 * kPi * k / 90);
      const cv::Vec3d h = H * cv::Vec3d(p.x, p.y, 1);
      const cv::Point2d q(h[0] / h[2], h[1] / h[2]);
      EXPECT_LT(img.distance(q), 1e-6) << "case " << i << " point " << k;
    }
    EXPECT_GE(img.a, img.b);
  }
}

TEST(Ellipse, DistanceMatchesBruteForceSampling) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 40; ++i) {
    const Ellipse e = random_ellipse(rng);
    for (int k = 0; k < 6; ++k) {
      // Inside, near, and far outside, including near the centre (the hard case).
      const double s = std::array<double, 6>{0.02, 0.5, 0.95, 1.03, 1.5, 3.0}[k];
      const double phi = kPi * U(rng);
      const cv::Point2d p = e.center() + s * e.radius_along(phi) * cv::Point2d(std::cos(phi), std::sin(phi));
      const double d = e.distance(p), ref = brute_distance(e, p);
      // Sampling at 2 pi / 200000 overestimates by at most ~(a * step)^2 / (2 d): well below this.
      EXPECT_NEAR(d, ref, 1e-4 + 1e-6 * e.a) << "ellipse " << i << " s " << s;
      EXPECT_LE(d, ref + 1e-9);
    }
  }
}

TEST(Ellipse, MaxRadialDifference) {
  const Ellipse e = Ellipse::circle(100, 100, 50);
  EXPECT_NEAR(ss::calib::max_radial_difference(e, e), 0, 1e-9);
  EXPECT_NEAR(ss::calib::max_radial_difference(e, Ellipse::circle(100, 100, 52)), 2, 1e-9);
  EXPECT_NEAR(ss::calib::max_radial_difference(e, Ellipse::circle(103, 100, 50)), 3, 1e-6);
}

// Noisy points on a known ellipse, a seventh of them outliers 3-12 px outside one side (like a
// cast shadow's edge), some scattered clutter: Ceres with the robust loss must beat the AMS fit.
TEST(Refine, CeresRecoversKnownEllipseBetterThanInitialFit) {
  const Ellipse truth{240.3, 180.7, 120.0, 96.0, 31.0};
  double worst_ratio = 0;
  for (int seed = 0; seed < 5; ++seed) {
    std::mt19937_64 rng(100 + seed);
    std::normal_distribution<double> N(0, 0.4);
    std::uniform_real_distribution<double> U(0, 1);
    std::vector<cv::Point2d> pts;
    for (int k = 0; k < 720; ++k) {
      const double t = 2 * kPi * k / 720;
      const cv::Point2d on = truth.point(t);
      const cv::Point2d dir = (on - truth.center()) / cv::norm(on - truth.center());
      if (t > 0.3 && t < 1.2) {
        pts.push_back(on + (3 + 9 * U(rng)) * dir);  // shadow side (14% of the rim): all outliers
      } else if (U(rng) < 0.05) {
        pts.push_back(on + (U(rng) - 0.5) * 60 * dir);  // clutter
      } else {
        pts.push_back(on + N(rng) * dir);
      }
    }
    const Ellipse init = ss::calib::detail::fit_ellipse_ams(pts);
    const auto ref = ss::calib::detail::refine_ceres(pts, init, false, true, 1.0, 100);
    const double e0 = ss::calib::max_radial_difference(truth, init);
    const double e1 = ss::calib::max_radial_difference(truth, ref.e);
    EXPECT_GT(ref.iterations, 0);
    EXPECT_LT(ref.final_cost, ref.initial_cost);
    EXPECT_GE(ref.e.a, ref.e.b);
    EXPECT_LT(e1, 1.0) << "seed " << seed;  // within a pixel everywhere on the curve
    EXPECT_GT(e0, 3.0) << "seed " << seed;  // the initial fit is pulled by the outliers
    EXPECT_LT(std::hypot(ref.e.cx - truth.cx, ref.e.cy - truth.cy), 0.5);
    worst_ratio = std::max(worst_ratio, e1 / e0);
  }
  EXPECT_LT(worst_ratio, 0.3);
}

TEST(Refine, CircleModeKeepsOneRadius) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0, 0.3);
  const Ellipse truth = Ellipse::circle(100.25, 90.5, 60);
  std::vector<cv::Point2d> pts;
  for (int k = 0; k < 360; ++k) {
    const double t = 2 * kPi * k / 360;
    pts.push_back(truth.center() + (60 + N(rng) + (k < 40 ? 8.0 : 0.0)) * cv::Point2d(std::cos(t), std::sin(t)));
  }
  const auto ref = ss::calib::detail::refine_ceres(pts, ss::calib::detail::fit_circle_lsq(pts), true, true, 1.0, 100);
  EXPECT_DOUBLE_EQ(ref.e.a, ref.e.b);
  EXPECT_NEAR(ref.e.cx, truth.cx, 0.15);
  EXPECT_NEAR(ref.e.cy, truth.cy, 0.15);
  EXPECT_NEAR(ref.e.a, 60, 0.1);
}

// Each refusal names its field.
TEST(Options, CheckRefusesBadValues) {
  EXPECT_NO_THROW(CalibOptions{}.check());
  auto expect_refused = [](auto mutate, const std::string& field) {
    CalibOptions o;
    mutate(o);
    try {
      o.check();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_refused([](CalibOptions& o) { o.size = 8; }, "size");
  expect_refused([](CalibOptions& o) { o.size = 100000; }, "size");
  expect_refused([](CalibOptions& o) { o.margin = ss::calib::kMinAtlasMargin - 1; }, "margin");
  expect_refused([](CalibOptions& o) { o.rays = 4; }, "rays");
  expect_refused([](CalibOptions& o) { o.loss_px = 0; }, "loss_px");
  expect_refused([](CalibOptions& o) { o.loss_px = std::nan(""); }, "loss_px");
  expect_refused([](CalibOptions& o) { o.final_window_frac = -0.1; }, "final_window_frac");
  expect_refused([](CalibOptions& o) { o.inlier_px = -1; }, "inlier_px");
  expect_refused([](CalibOptions& o) { o.min_support = 0; }, "min_support");
  expect_refused([](CalibOptions& o) { o.ambiguity = 1.5; }, "ambiguity");
  expect_refused([](CalibOptions& o) { o.min_radius_frac = 0.5; }, "min_radius_frac");
  expect_refused([](CalibOptions& o) { o.max_iterations = 0; }, "max_iterations");
  expect_refused([](CalibOptions& o) { o.hint = ss::calib::Hint{10, 10, 1}; }, "hint");
  expect_refused([](CalibOptions& o) { o.hint = ss::calib::Hint{std::nan(""), 10, 50}; }, "hint");
  EXPECT_THROW(ss::calib::parse_shape("oval"), std::invalid_argument);
  EXPECT_EQ(ss::calib::parse_shape("ellipse"), ss::calib::Shape::Ellipse);
  EXPECT_THROW(ss::calib::parse_loss("l2"), std::invalid_argument);
  // calibrate checks too, and refuses images it cannot read.
  CalibOptions bad;
  bad.size = 1;
  EXPECT_THROW(ss::calib::calibrate(cv::Mat(100, 100, CV_8UC3, cv::Scalar::all(200)), bad), std::invalid_argument);
  EXPECT_THROW(ss::calib::calibrate(cv::Mat(100, 100, CV_8UC1, cv::Scalar::all(200))), std::invalid_argument);
  EXPECT_THROW(ss::calib::calibrate(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(200))), std::invalid_argument);
}

// Paper with uneven light and grain: 480 x 360.
cv::Mat paper(std::uint64_t seed) {
  cv::Mat img(360, 480, CV_8UC3);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0, 2.0);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const double light = 0.88 + 0.1 * x / img.cols + 0.04 * y / img.rows;
      const double g = N(rng);
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(246 * light + g),
                                          cv::saturate_cast<uchar>(240 * light + g),
                                          cv::saturate_cast<uchar>(228 * light + g));
    }
  }
  return img;
}

// A shaded red sphere (Lambert, light from the upper left), anti-aliased rim.
void draw_sphere(cv::Mat& img, double cx, double cy, double r) {
  const cv::Vec3d L = cv::normalize(cv::Vec3d(-0.5, -0.6, 0.62));
  for (int y = std::max(0, int(cy - r - 2)); y < std::min(img.rows, int(cy + r + 3)); ++y) {
    for (int x = std::max(0, int(cx - r - 2)); x < std::min(img.cols, int(cx + r + 3)); ++x) {
      const double dx = (x - cx) / r, dy = (y - cy) / r, d = std::hypot(x - cx, y - cy);
      const double cover = std::clamp(r - d + 0.5, 0.0, 1.0);
      if (cover <= 0) continue;
      const double nz = std::sqrt(std::max(0.0, 1 - dx * dx - dy * dy));
      const double shade = 0.25 + 0.75 * std::max(0.0, dx * L[0] + dy * L[1] + nz * L[2]);
      const cv::Vec3d col(200 * shade, 60 * shade, 50 * shade);
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(cover * col[c] + (1 - cover) * p[c]);
    }
  }
}

TEST(Calibrate, BlankSheetIsNoSphere) {
  EXPECT_THROW(ss::calib::calibrate(paper(1)), ss::calib::NoSphereError);
  // A few pencil strokes are still no sphere.
  cv::Mat img = paper(2);
  cv::line(img, {40, 300}, {440, 280}, cv::Scalar(90, 90, 90), 2, cv::LINE_AA);
  cv::line(img, {60, 60}, {160, 90}, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  cv::line(img, {300, 40}, {420, 120}, cv::Scalar(100, 100, 100), 1, cv::LINE_AA);
  try {
    const auto r = ss::calib::calibrate(img);
    ADD_FAILURE() << "found " << r.ellipse.to_json().dump() << " support " << r.support;
  } catch (const ss::calib::NoSphereError&) {
  }
}

// A lone colour swatch (a filled rectangle or square) on a blank sheet is no sphere: its colour
// continues past any fitted circle at its corners. With a hint it is taken anyway.
TEST(Calibrate, LoneSwatchIsNoSphereUnlessHinted) {
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    cv::Mat img = k == 3 ? cv::Mat(360, 480, CV_8UC3, cv::Scalar(225, 236, 242)) : paper(10 + k);
    const cv::Rect rect = k == 2 ? cv::Rect(180, 120, 90, 90) : k == 3 ? cv::Rect(180, 120, 80, 56) : cv::Rect(200 + 20 * k, 150, 70, 50);
    cv::rectangle(img, rect, cv::Scalar(60 + 40 * k, 120, 200 - 30 * k), cv::FILLED);
    try {
      const auto r = ss::calib::calibrate(img);
      ADD_FAILURE() << "found " << r.ellipse.to_json().dump() << " support " << r.support;
    } catch (const ss::calib::NoSphereError& e) {
      EXPECT_NE(std::string(e.what()).find("not round"), std::string::npos) << e.what();
    }
    ss::calib::CalibOptions opt;
    opt.hint = ss::calib::Hint{rect.x + 0.5 * rect.width, rect.y + 0.5 * rect.height, 0.5 * rect.width};
    EXPECT_NO_THROW(ss::calib::calibrate(img, opt));
  }
}

// Uniform noise has edges on any circle but no colour step across one: no sphere, at several sizes.
TEST(Calibrate, UniformNoiseIsNoSphere) {
  const cv::Size sizes[] = {{480, 360}, {100, 100}, {256, 256}};
  int k = 0;
  for (const cv::Size sz : sizes) {
    for (int gray = 0; gray < 2; ++gray, ++k) {
      SCOPED_TRACE(k);
      cv::Mat img(sz, CV_8UC3);
      std::mt19937_64 rng(100 + k);
      for (int y = 0; y < img.rows; ++y) {
        for (int x = 0; x < img.cols; ++x) {
          const auto v = static_cast<uchar>(rng() % 256);
          img.at<cv::Vec3b>(y, x) = gray ? cv::Vec3b(v, v, v) : cv::Vec3b(v, static_cast<uchar>(rng() % 256), static_cast<uchar>(rng() % 256));
        }
      }
      try {
        const auto r = ss::calib::calibrate(img);
        ADD_FAILURE() << "found " << r.ellipse.to_json().dump() << " support " << r.support << " snr "
                      << ss::calib::rim_evidence(img, r.ellipse).snr;
      } catch (const ss::calib::NoSphereError&) {
      }
    }
  }
}

// The rim evidence on a drawn sphere: a clear step across the rim, no spill; on a square swatch, the
// four corners spill.
TEST(Calibrate, RimEvidenceSeesSphereAndSquareCorners) {
  cv::Mat img = paper(7);
  draw_sphere(img, 240, 180, 90);
  const auto ev = ss::calib::rim_evidence(img, ss::calib::Ellipse::circle(240, 180, 90));
  EXPECT_GT(ev.snr, 3.0);
  EXPECT_EQ(ev.spill_runs, 0);
  cv::Mat sq = paper(8);
  cv::rectangle(sq, cv::Rect(180, 120, 120, 120), cv::Scalar(200, 80, 60), cv::FILLED);
  EXPECT_EQ(ss::calib::rim_evidence(sq, ss::calib::Ellipse::circle(239.5, 179.5, 60)).spill_runs, 4);
}

TEST(Calibrate, OneSphereFound) {
  cv::Mat img = paper(3);
  draw_sphere(img, 240.4, 175.6, 100);
  const auto r = ss::calib::calibrate(img);
  EXPECT_NEAR(r.ellipse.cx, 240.4, 0.5);
  EXPECT_NEAR(r.ellipse.cy, 175.6, 0.5);
  EXPECT_NEAR(r.ellipse.mean_radius(), 100, 0.7);
}

TEST(Calibrate, TwoEqualSpheresAreAmbiguousAndHintResolves) {
  cv::Mat img = paper(4);
  draw_sphere(img, 120, 180, 80);
  draw_sphere(img, 360, 180, 80);
  try {
    ss::calib::calibrate(img);
    ADD_FAILURE() << "two equal spheres accepted";
  } catch (const ss::calib::NoSphereError& e) {
    EXPECT_NE(std::string(e.what()).find("ambiguous"), std::string::npos) << e.what();
  }
  for (double hx : {120.0, 360.0}) {
    CalibOptions o;
    o.hint = ss::calib::Hint{hx + 6, 174, 75};  // rough
    const auto r = ss::calib::calibrate(img, o);
    EXPECT_NEAR(r.ellipse.cx, hx, 0.5);
    EXPECT_NEAR(r.ellipse.cy, 180, 0.5);
    EXPECT_NEAR(r.ellipse.mean_radius(), 80, 0.7);
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Calibrate, SameInputSameBytesAndJsonFields) {
  const auto c = ss::calib::sets::make_case(5);  // a tilted photo (seed / 4 odd)
  ss::testing::TempDir dir;
  CalibOptions opt;
  opt.size = 128;
  std::string json[2], png[2];
  for (int k = 0; k < 2; ++k) {
    const auto r = ss::calib::calibrate(c.rgb, opt);
    const std::string path = dir.file("atlas" + std::to_string(k) + ".json");
    ss::save_atlas(path, r.atlas, ss::calib::calibration_json(r, opt, "scan.png"));
    json[k] = slurp(path);
    png[k] = slurp(dir.file("atlas" + std::to_string(k) + ".png"));
  }
  ASSERT_FALSE(png[0].empty());
  EXPECT_EQ(png[0], png[1]);
  EXPECT_EQ(slurp(dir.file("atlas0_paper.png")), slurp(dir.file("atlas1_paper.png")));
  const auto j0 = nlohmann::json::parse(json[0]), j1 = nlohmann::json::parse(json[1]);
  auto strip = [](nlohmann::json j) {  // the PNGs' file names differ by construction
    j["atlas"].erase("image");
    if (j.contains("paper_sample")) j["paper_sample"].erase("image");
    return j.dump();
  };
  EXPECT_EQ(strip(j0), strip(j1));

  const auto& j = j0;
  for (const char* key : {"ellipse", "initial"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    for (const char* f : {"cx", "cy", "a", "b", "angle_deg"}) ASSERT_TRUE(j[key][f].is_number()) << key << "." << f;
    EXPECT_GE(j[key]["a"].get<double>(), j[key]["b"].get<double>());
    EXPECT_GE(j[key]["angle_deg"].get<double>(), 0.0);
    EXPECT_LT(j[key]["angle_deg"].get<double>(), 180.0);
  }
  // The reported ellipse is the truth (this case's exact rim image) to well under a pixel.
  EXPECT_NEAR(j["ellipse"]["cx"].get<double>(), c.truth.cx, 1.0);
  EXPECT_NEAR(j["ellipse"]["cy"].get<double>(), c.truth.cy, 1.0);
  EXPECT_NEAR(j["ellipse"]["a"].get<double>(), c.truth.a, 0.01 * c.truth.a);
  const auto& fit = j["fit"];
  ASSERT_TRUE(fit["rms_px"].is_number());
  EXPECT_GT(fit["rms_px"].get<double>(), 0.0);
  EXPECT_LT(fit["rms_px"].get<double>(), 2.5);
  ASSERT_TRUE(fit["inliers"].is_number_integer());
  ASSERT_TRUE(fit["points"].is_number_integer());
  ASSERT_TRUE(fit["iterations"].is_number_integer());
  EXPECT_GT(fit["iterations"].get<int>(), 0);
  EXPECT_LE(fit["inliers"].get<int>(), fit["points"].get<int>());
  EXPECT_GT(fit["inliers"].get<int>(), 0.35 * opt.rays);
  const auto& atlas = j["atlas"];
  EXPECT_EQ(atlas["image"].get<std::string>(), "atlas0.png");
  EXPECT_EQ(atlas["size"][0].get<int>(), 128 + 2 * 16 + 1);
  EXPECT_EQ(atlas["margin"].get<int>(), 16);
  EXPECT_NEAR(atlas["radius"].get<double>(), 64, 1e-9);
  EXPECT_NEAR(atlas["center"][0].get<double>(), 80, 1e-9);
  ASSERT_EQ(j["background"].size(), 3u);
  for (const auto& v : j["background"]) EXPECT_GT(v.get<int>(), 120);  // paper, not ink
  // It loads back as an atlas.
  const ss::StyleAtlas back = ss::load_atlas(dir.file("atlas0.json"));
  EXPECT_EQ(back.rgb.cols, 161);
  EXPECT_EQ(back.margin, 16);
}

}  // namespace
