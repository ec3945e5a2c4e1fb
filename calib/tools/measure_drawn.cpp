// calib_measure_drawn [DRAWN_DIR] [ANNOTATIONS_JSON]: our calibration and OpenCV's HoughCircles
// on the real drawings, against our hand annotations (calib/sets/drawn_annotations.json). Prints a
// markdown table: centre error and outline error as % of the annotated radius. When the drawings
// are not there (they live outside the repository, in ../shared/data/drawn), it says so and exits 0.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/calib/calib.hpp"
#include "ss/core/core.hpp"

namespace fs = std::filesystem;
using ss::calib::Ellipse;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The annotated rim: an axis-aligned ellipse through the four extreme points, or, when one of them
// could not be seen (null), the circle whose diameter is the opposite pair and which passes through
// the remaining point.
Ellipse truth_of(const nlohmann::json& a) {
  const bool nl = a["left"].is_null(), nr = a["right"].is_null(), nt = a["top"].is_null(), nb = a["bottom"].is_null();
  if (nl + nr + nt + nb > 1) throw std::invalid_argument("an annotation needs three of left/right/top/bottom");
  if (nt || nb) {
    const double l = a["left"], r = a["right"], rad = 0.5 * (r - l);
    return Ellipse::circle(0.5 * (l + r), nb ? double(a["top"]) + rad : double(a["bottom"]) - rad, rad);
  }
  if (nl || nr) {
    const double t = a["top"], b = a["bottom"], rad = 0.5 * (b - t);
    return Ellipse::circle(nr ? double(a["left"]) + rad : double(a["right"]) - rad, 0.5 * (t + b), rad);
  }
  const double l = a["left"], r = a["right"], t = a["top"], b = a["bottom"];
  return Ellipse{0.5 * (l + r), 0.5 * (t + b), 0.5 * (r - l), 0.5 * (b - t), 0.0}.normalised();
}

// Mean distance from the annotated curve to the fitted one, over 360 directions.
double mean_curve_distance(const Ellipse& truth, const Ellipse& e) {
  double s = 0;
  for (int k = 0; k < 360; ++k) {
    const double phi = k * std::numbers::pi / 180;
    s += e.distance(truth.center() + truth.radius_along(phi) * cv::Point2d(std::cos(phi), std::sin(phi)));
  }
  return s / 360;
}

std::optional<Ellipse> hough(const cv::Mat& rgb) {
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  cv::medianBlur(gray, gray, 5);
  const int s = std::min(gray.cols, gray.rows);
  for (double acc : {30.0, 20.0, 10.0}) {
    std::vector<cv::Vec3f> circles;
    cv::HoughCircles(gray, circles, cv::HOUGH_GRADIENT, 1, s / 4.0, 100, acc, static_cast<int>(0.05 * s),
                     static_cast<int>(0.6 * s));
    if (!circles.empty()) return Ellipse::circle(circles[0][0], circles[0][1], circles[0][2]);
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : std::string(SS_SOURCE_DIR) + "/../shared/data/drawn";
  const std::string ann_path = argc > 2 ? argv[2] : std::string(SS_SOURCE_DIR) + "/calib/sets/drawn_annotations.json";
  if (!fs::is_directory(dir)) {
    std::printf("calib_measure_drawn: no drawings at %s; nothing measured\n", dir.c_str());
    return 0;
  }
  try {
    const auto bytes = ss::read_file(ann_path, "annotations");
    const auto ann = nlohmann::json::parse(bytes.begin(), bytes.end());
    std::vector<double> ours_c, ours_o, hough_c, hough_o;
    int found = 0, total = 0, hough_found = 0;
    std::printf("| drawing | ours centre %% r | ours outline %% r | ours max %% r | Hough centre %% r | Hough outline %% r |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (const auto& [name, a] : ann["drawings"].items()) {
      const fs::path file = fs::path(dir) / name;
      if (!fs::exists(file)) continue;
      ++total;
      const cv::Mat rgb = ss::load_rgb8(file.string());
      const Ellipse t = truth_of(a);
      const double R = t.mean_radius();
      std::string row = "| " + name + " | ";
      char buf[200];
      try {
        const auto r = ss::calib::calibrate(rgb);
        ++found;
        const double c = 100 * cv::norm(r.ellipse.center() - t.center()) / R;
        const double o = 100 * mean_curve_distance(t, r.ellipse) / R;
        const double m = 100 * ss::calib::max_radial_difference(t, r.ellipse) / R;
        ours_c.push_back(c);
        ours_o.push_back(o);
        std::snprintf(buf, sizeof buf, "%.2f | %.2f | %.2f | ", c, o, m);
        row += buf;
      } catch (const std::exception& e) {
        row += std::string("not found (") + e.what() + ") | | | ";
      }
      if (const auto h = hough(rgb)) {
        ++hough_found;
        const double c = 100 * cv::norm(h->center() - t.center()) / R;
        const double o = 100 * mean_curve_distance(t, *h) / R;
        hough_c.push_back(c);
        hough_o.push_back(o);
        std::snprintf(buf, sizeof buf, "%.2f | %.2f |", c, o);
        row += buf;
      } else {
        row += "none | |";
      }
      std::printf("%s\n", row.c_str());
    }
    std::printf("\nours: found %d/%d, centre median %.2f%% of r, outline (mean distance) median %.2f%% of r\n", found,
                total, median(ours_c), median(ours_o));
    std::printf("HoughCircles: found %d/%d, centre median %.2f%% of r, outline median %.2f%% of r\n", hough_found, total,
                median(hough_c), median(hough_o));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calib_measure_drawn: %s\n", e.what());
    return 1;
  }
  return 0;
}
