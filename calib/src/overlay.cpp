// The pictures a calibration gives a person to check it by: on success the fit and its points on the
// scan (the other candidates and their verdicts are in the JSON); on failure every candidate
// examined and why it was refused, in a legend below the scan.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/calib/calibrate.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

namespace {

int line_width(const cv::Mat& img) { return std::max(1, static_cast<int>(std::lround(std::min(img.cols, img.rows) / 500.0))); }

void draw_ellipse(cv::Mat& out, const Ellipse& e, cv::Scalar col, int thick) {
  constexpr int kShift = 4;
  const double k = 1 << kShift;
  if (!(e.a > 0 && e.b > 0) || !std::isfinite(e.cx) || !std::isfinite(e.cy) || e.a > 1e5) return;
  cv::ellipse(out, cv::Point(static_cast<int>(std::lround(e.cx * k)), static_cast<int>(std::lround(e.cy * k))),
              cv::Size(static_cast<int>(std::lround(e.a * k)), static_cast<int>(std::lround(e.b * k))), e.angle_deg, 0, 360,
              col, thick, cv::LINE_AA, kShift);
}

void draw_points(cv::Mat& out, const std::vector<cv::Point2d>& pts, cv::Scalar col, int radius) {
  for (const auto& p : pts) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    cv::circle(out, cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))), radius, col, cv::FILLED,
               cv::LINE_AA);
  }
}

// Distinct colours for the candidates (RGB), none of them the success overlay's green.
const cv::Scalar kPalette[] = {{255, 60, 200}, {0, 200, 255}, {255, 150, 0}, {150, 90, 255}, {255, 60, 60},
                               {0, 170, 150},  {200, 200, 0}, {120, 60, 20}};
cv::Scalar colour_of(std::size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

double font_scale(const cv::Mat& img) { return std::clamp(std::max(img.cols, img.rows) / 1800.0, 0.35, 1.2); }

// Words wrapped to lines no wider than `width` px at the font's scale.
std::vector<std::string> wrap(const std::string& text, int width, double scale) {
  std::vector<std::string> lines;
  std::string line, word;
  auto fits = [&](const std::string& s) { return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, nullptr).width <= width; };
  auto push_word = [&] {
    if (word.empty()) return;
    const std::string tried = line.empty() ? word : line + " " + word;
    if (fits(tried) || line.empty()) {
      line = tried;
    } else {
      lines.push_back(line);
      line = word;
    }
    word.clear();
  };
  for (char ch : text) {
    if (ch == ' ') push_word();
    else word += ch;
  }
  push_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

struct LegendEntry {
  std::string text;
  cv::Scalar colour;
};

// The legend's lines, wrapped to `width` px, with the colour of each entry's swatch.
struct LegendLayout {
  std::vector<std::pair<std::vector<std::string>, cv::Scalar>> blocks;
  int rows = 0, widest = 0, line_h = 0, baseline = 0, pad = 0, swatch = 0;
  double scale = 1;
  cv::Size size() const { return {widest + 3 * pad + swatch, rows * line_h + 2 * pad}; }
};
LegendLayout layout(const std::vector<LegendEntry>& entries, int width, double scale) {
  LegendLayout L;
  L.scale = scale;
  L.pad = std::max(3, static_cast<int>(6 * scale));
  L.swatch = std::max(6, static_cast<int>(14 * scale));
  L.line_h = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, scale, 1, &L.baseline).height + L.baseline + 2;
  const int text_w = std::max(60, width - 3 * L.pad - L.swatch);
  for (const auto& e : entries) {
    auto lines = wrap(e.text, text_w, scale);
    for (const auto& l : lines) L.widest = std::max(L.widest, cv::getTextSize(l, cv::FONT_HERSHEY_SIMPLEX, scale, 1, nullptr).width);
    L.rows += static_cast<int>(lines.size());
    L.blocks.emplace_back(std::move(lines), e.colour);
  }
  return L;
}
void draw_layout(cv::Mat& out, const LegendLayout& L, cv::Point origin) {
  int y = origin.y + L.pad;
  for (const auto& [lines, colour] : L.blocks) {
    cv::rectangle(out, cv::Rect(origin.x + L.pad, y + 2, L.swatch, std::max(4, L.line_h - 4)), colour, cv::FILLED);
    for (const auto& l : lines) {
      y += L.line_h;
      cv::putText(out, l, cv::Point(origin.x + 2 * L.pad + L.swatch, y - L.baseline - 1), cv::FONT_HERSHEY_SIMPLEX, L.scale,
                  cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
    }
  }
}

// The image with a pale panel below it holding the legend.
cv::Mat with_legend_below(const cv::Mat& img, const std::vector<LegendEntry>& entries) {
  const LegendLayout L = layout(entries, img.cols, font_scale(img));
  cv::Mat out(img.rows + L.size().height, img.cols, img.type(), cv::Scalar(250, 250, 250));
  img.copyTo(out(cv::Rect(0, 0, img.cols, img.rows)));
  draw_layout(out, L, {0, img.rows});
  return out;
}

// A refusal's message without its opening ("no sphere found: the best outline (x, y, r) "), which
// the legend's numbering already says.
std::string reason_only(const std::string& v) {
  const std::size_t close = v.find(") ");
  if (v.rfind("no sphere found: the best", 0) == 0 && close != std::string::npos) return v.substr(close + 2);
  return v;
}

// "2 (412, 230, r 118): <verdict>"
std::string describe(std::size_t i, const CandidateReport& c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%zu (%.0f, %.0f, r %.0f): ", i + 1, c.outline.cx, c.outline.cy, c.outline.mean_radius());
  return buf + reason_only(c.verdict);
}

void label(cv::Mat& out, std::size_t i, const Ellipse& e, cv::Scalar col) {
  const double scale = font_scale(out) * 1.3;
  const cv::Point p(static_cast<int>(std::lround(e.cx - 0.71 * e.a)), static_cast<int>(std::lround(e.cy - 0.71 * e.a)));
  cv::putText(out, std::to_string(i + 1), p, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  cv::putText(out, std::to_string(i + 1), p, cv::FONT_HERSHEY_SIMPLEX, scale, col, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat draw_overlay(const cv::Mat& rgb8, const CalibResult& r) {
  check_image(rgb8, "image", CV_8UC3);
  cv::Mat out = rgb8.clone();
  const int t = line_width(out);
  draw_surroundings(out, r.ellipse, r.surroundings);
  draw_ellipse(out, r.initial, cv::Scalar(40, 90, 255), t);
  std::vector<cv::Point2d> used, rejected;
  for (const auto& p : r.rejected) rejected.push_back(p.p);
  for (const auto& p : r.used) used.push_back(p.p);
  draw_points(out, rejected, cv::Scalar(255, 0, 0), t + 1);
  draw_points(out, used, cv::Scalar(255, 230, 0), t);
  draw_ellipse(out, r.ellipse, cv::Scalar(0, 220, 0), t);
  const cv::Point c(static_cast<int>(std::lround(r.ellipse.cx)), static_cast<int>(std::lround(r.ellipse.cy)));
  cv::drawMarker(out, c, cv::Scalar(0, 220, 0), cv::MARKER_CROSS, 6 * t + 6, t);
  return out;
}

cv::Mat draw_failure_overlay(const cv::Mat& rgb8, const CalibDiagnosis& d) {
  check_image(rgb8, "image", CV_8UC3);
  cv::Mat out = rgb8.clone();
  const int t = line_width(out);
  for (std::size_t i = d.candidates.size(); i-- > 0;) {  // the best-ranked drawn last, on top
    const CandidateReport& c = d.candidates[i];
    const cv::Scalar col = colour_of(i);
    draw_points(out, c.points, col, t);
    draw_ellipse(out, c.outline, col, c.traced ? t : 1);
    label(out, i, c.outline, col);
  }
  std::vector<LegendEntry> legend = {{d.outcome.empty() ? std::string("no sphere found") : d.outcome, cv::Scalar(60, 60, 60)}};
  for (std::size_t i = 0; i < d.candidates.size(); ++i) legend.push_back({describe(i, d.candidates[i]), colour_of(i)});
  return with_legend_below(out, legend);
}

}  // namespace ss::calib
