#include "synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/rng.hpp"

namespace ss::calib::sets {

const char* to_string(Style s) {
  switch (s) {
    case Style::Shaded: return "shaded";
    case Style::InkOutline: return "ink-outline";
    case Style::Hatched: return "hatched";
    case Style::Pale: return "pale";
    case Style::HatchShort: return "hatch-short";
    case Style::Stipple: return "stipple";
    case Style::FaintPencil: return "faint-pencil";
    case Style::TableFade: return "table-fade";
  }
  return "?";
}

const char* to_string(Mount m) {
  switch (m) {
    case Mount::Scan: return "scan";
    case Mount::Photo: return "photo";
    case Mount::PhotoCorners: return "photo-corners";
    case Mount::PhotoFrame: return "photo-frame";
  }
  return "?";
}

std::string SynthCase::describe() const {
  std::ostringstream os;
  os << to_string(style) << " " << to_string(mount);
  if (tilt_deg > 0) os << " tilt " << std::lround(tilt_deg);
  if (implied_rim > 0) os << " implied " << std::lround(100 * implied_rim) << "%";
  os << " jpeg " << jpeg_quality << " truth (" << truth.cx << ", "
     << truth.cy << ", " << truth.a << " x " << truth.b << " @ " << truth.angle_deg << ")";
  return os.str();
}

namespace {

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
double smoothstep(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3 - 2 * t);
}
cv::Vec3d mix(const cv::Vec3d& a, const cv::Vec3d& b, double t) { return a * (1 - t) + b * t; }

// A colour of given lightness (0..255) and random hue and saturation.
cv::Vec3d random_colour(Rng& rng, double lightness, double saturation) {
  const double h = rng.uniform(0, 2 * std::numbers::pi);
  cv::Vec3d c(std::cos(h), std::cos(h - 2.094), std::cos(h + 2.094));
  return cv::Vec3d(lightness, lightness, lightness) + saturation * c;
}

}  // namespace

// Sensor noise, then 8 bits and, four times in five when `jpeg`, a JPEG round trip at a quality
// from 60 to 92; both sets draw these from their case's generator last, in this order.
cv::Mat as_scanned(const cv::Mat& img, Rng& rng, bool jpeg, int& jpeg_quality) {
  const double sigma = rng.uniform(1.0, 4.0);
  cv::Mat rgb8(img.rows, img.cols, CV_8UC3);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3f v = img.at<cv::Vec3f>(y, x);
      cv::Vec3b& o = rgb8.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) o[k] = cv::saturate_cast<std::uint8_t>(v[k] + sigma * rng.normal());
    }
  }
  jpeg_quality = 0;
  if (jpeg && rng.uniform() < 0.8) {
    jpeg_quality = 60 + static_cast<int>(rng.below(33));
    cv::Mat bgr;
    cv::cvtColor(rgb8, bgr, cv::COLOR_RGB2BGR);
    std::vector<unsigned char> buf;
    cv::imencode(".jpg", bgr, buf, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
    cv::cvtColor(cv::imdecode(buf, cv::IMREAD_COLOR), rgb8, cv::COLOR_BGR2RGB);
  }
  return rgb8;
}

SynthCase make_case(std::uint64_t seed, const SynthOptions& opt) {
  Rng rng = Rng::derived(0xca11b, seed);
  SynthCase out;
  out.style = static_cast<Style>(seed % 4);
  out.mount = (seed / 4) % 2 == 1 ? Mount::Photo : Mount::Scan;
  const int W = opt.width, H = opt.height;
  const double short_side = std::min(W, H);

  // The sheet: paper tint, the sphere, its shadow, a horizon behind it.
  const cv::Vec3d paper = rng.uniform() < 0.3 ? cv::Vec3d(rng.uniform(175, 200), rng.uniform(150, 170), rng.uniform(115, 135))
                                              : cv::Vec3d(rng.uniform(225, 245), rng.uniform(220, 240), rng.uniform(205, 235));
  const double r = rng.uniform(0.2, 0.3) * short_side;
  const double cx = rng.uniform(0.4, 0.6) * W, cy = rng.uniform(0.38, 0.55) * H;
  const double la = rng.uniform(0.6, 2.5);  // light from upper left to upper right
  const cv::Vec3d light(std::cos(la) * 0.6, 0.55, 0.58);
  const cv::Vec3d L = light / cv::norm(light);
  const bool horizon = rng.uniform() < 0.6;
  const double horizon_y = cy - r * rng.uniform(0.1, 0.7);
  const double wall = rng.uniform(0.85, 0.95);
  const double sh_dx = rng.uniform(0.2, 0.8) * r * (L[0] > 0 ? -1 : 1), sh_a = rng.uniform(0.9, 1.3) * r,
               sh_b = rng.uniform(0.25, 0.4) * r;
  const double sh_cx = cx + sh_dx, sh_cy = cy + r - 0.5 * sh_b;  // overlaps the sphere's bottom
  const double sh_dark = rng.uniform(0.35, 0.7);
  const cv::Vec3d albedo = random_colour(rng, rng.uniform(110, 170), rng.uniform(30, 70));
  const cv::Vec3d ink(rng.uniform(15, 40), rng.uniform(15, 40), rng.uniform(20, 45));
  const double line_w = rng.uniform(2.0, 5.0);
  const double hatch_angle = rng.uniform(0, std::numbers::pi), hatch_period = rng.uniform(3.0, 6.0);
  const cv::Vec3d pencil(rng.uniform(60, 90), rng.uniform(60, 90), rng.uniform(65, 95));
  const double pale_delta = rng.uniform(4, 12);  // how far the pale style's lit side is from the paper

  cv::Mat sheet(H, W, CV_32FC3);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      cv::Vec3d c = paper * (1.0 + 0.03 * (rng.uniform() - 0.5));  // grain
      if (horizon && y < horizon_y) c *= wall;
      // Cast shadow (soft edged), under the sphere.
      const double sx = (x - sh_cx) / sh_a, sy = (y - sh_cy) / sh_b;
      const double sd = (std::sqrt(sx * sx + sy * sy) - 1.0) * sh_b;  // ~px outside the shadow
      c *= 1.0 - sh_dark * (1.0 - smoothstep(-2.0, 2.0, sd));
      // The sphere, antialiased by its exact coverage of the pixel along the rim's normal.
      const double dx = x - cx, dy = y - cy, d = std::hypot(dx, dy);
      const double cover = clamp01(r - d + 0.5);
      if (cover > 0) {
        const double nx = dx / r, ny = -dy / r, nz = std::sqrt(std::max(0.0, 1 - nx * nx - ny * ny));
        const double lam = std::max(0.0, nx * L[0] + ny * L[1] + nz * L[2]);
        cv::Vec3d s;
        switch (out.style) {
          case Style::Shaded: {
            const double spec = std::pow(std::max(0.0, 2 * lam * nz - L[2]), 30.0);
            s = albedo * (0.3 + 0.8 * lam) + cv::Vec3d(255, 255, 255) * 0.6 * spec;
            s *= 1.0 + 0.06 * (rng.uniform() - 0.5);
            break;
          }
          case Style::InkOutline: {
            const double tone = lam > 0.75 ? 1.15 : lam > 0.35 ? 0.85 : 0.55;
            s = albedo * tone;
            break;
          }
          case Style::Hatched: {
            const double darkness = 1 - lam;
            const double u = (x * std::cos(hatch_angle) + y * std::sin(hatch_angle)) / hatch_period;
            const double stroke = 0.5 + 0.5 * std::cos(2 * std::numbers::pi * u);
            const double ink_amt = clamp01((stroke - (1.0 - 0.9 * darkness)) * 4.0) * 0.8;
            s = mix(paper * 0.96, pencil, ink_amt);
            break;
          }
          default: {  // Pale (the hard styles are drawn by hard.cpp)
            const cv::Vec3d lit = paper - cv::Vec3d(pale_delta, pale_delta, pale_delta * 0.5);
            s = mix(lit, albedo * 0.7, std::pow(1 - lam, 1.5));
            break;
          }
        }
        c = mix(c, s, cover);
      }
      if (out.style == Style::InkOutline) {
        const double a = clamp01(0.5 * line_w - std::abs(d - r) + 0.5);
        c = mix(c, ink, a);
      }
      sheet.at<cv::Vec3f>(y, x) = cv::Vec3f(c);
    }
  }
  // Clutter away from the sphere: pencil marks and colour swatches.
  if (opt.clutter) {
    auto away = [&](double x, double y, double pad) { return std::hypot(x - cx, y - cy) > r * 1.25 + pad; };
    const int marks = 3 + static_cast<int>(rng.below(4));
    for (int k = 0; k < marks; ++k) {
      const double x0 = rng.uniform(0, W), y0 = rng.uniform(0, H), ang = rng.uniform(0, std::numbers::pi),
                   len = rng.uniform(0.05, 0.2) * W;
      const double x1 = x0 + len * std::cos(ang), y1 = y0 + len * std::sin(ang);
      if (!away(x0, y0, 0) || !away(x1, y1, 0) || !away(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0)) continue;
      cv::line(sheet, cv::Point(int(x0), int(y0)), cv::Point(int(x1), int(y1)), cv::Scalar(pencil[0], pencil[1], pencil[2]),
               1 + static_cast<int>(rng.below(2)), cv::LINE_AA);
    }
    const int swatches = 1 + static_cast<int>(rng.below(3));
    for (int k = 0; k < swatches; ++k) {
      const double w = rng.uniform(0.05, 0.1) * W, h = rng.uniform(0.04, 0.08) * H;
      const double x0 = rng.uniform(0, W - w), y0 = rng.uniform(0, H - h);
      bool ok = true;
      for (double fx : {0.0, 0.5, 1.0}) {
        for (double fy : {0.0, 0.5, 1.0}) ok = ok && away(x0 + fx * w, y0 + fy * h, 4);
      }
      if (!ok) continue;
      const cv::Vec3d col = random_colour(rng, rng.uniform(90, 180), rng.uniform(40, 80));
      cv::rectangle(sheet, cv::Rect(int(x0), int(y0), int(w), int(h)), cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
    }
  }
  if (horizon && rng.uniform() < 0.6) {
    const cv::Scalar lc(pencil[0] + 40, pencil[1] + 40, pencil[2] + 40);
    // The table edge behind the sphere: drawn up to the rim on both sides.
    const int yl = static_cast<int>(horizon_y);
    const double half = std::sqrt(std::max(0.0, r * r - (horizon_y - cy) * (horizon_y - cy)));
    cv::line(sheet, cv::Point(0, yl), cv::Point(static_cast<int>(cx - half - 2), yl), lc, 1, cv::LINE_AA);
    cv::line(sheet, cv::Point(static_cast<int>(cx + half + 2), yl), cv::Point(W - 1, yl), lc, 1, cv::LINE_AA);
  }
  // Uneven light over the whole sheet.
  {
    const double gx = rng.uniform(-0.2, 0.2), gy = rng.uniform(-0.2, 0.2), vig = rng.uniform(0.1, 0.35);
    const double px = rng.uniform(0.2, 0.8), py = rng.uniform(0.2, 0.8);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const double u = double(x) / W - px, v = double(y) / H - py;
        const double light_k = std::clamp(1.0 + gx * u + gy * v - vig * (u * u + v * v), 0.4, 1.2);
        sheet.at<cv::Vec3f>(y, x) *= static_cast<float>(light_k);
      }
    }
  }

  out.truth = out.sheet_rim = Ellipse::circle(cx, cy, r);
  out.sheet_size = cv::Size(W, H);
  cv::Mat img;
  if (out.photo()) {
    // A tilted sheet: the top edge farther from the camera, a little rotation, the sheet's corners
    // near the image's, the table around it.
    const double t = rng.uniform(0.04, 0.12), rot = rng.uniform(-0.06, 0.06), side = rng.uniform(-0.05, 0.05);
    std::vector<cv::Point2f> src = {{0, 0}, {float(W), 0}, {float(W), float(H)}, {0, float(H)}};
    std::vector<cv::Point2f> dst = {{float((t + side) * W), float(0.04 * H)},
                                    {float((1 - t + side) * W), float(0.04 * H)},
                                    {float(1.02 * W), float(0.98 * H)},
                                    {float(-0.02 * W), float(0.98 * H)}};
    const cv::Point2f c0(0.5f * W, 0.5f * H);
    for (auto& p : dst) {
      const cv::Point2f q = p - c0;
      p = c0 + cv::Point2f(float(q.x * std::cos(rot) - q.y * std::sin(rot)), float(q.x * std::sin(rot) + q.y * std::cos(rot)));
    }
    const cv::Mat Hm = cv::getPerspectiveTransform(src, dst);
    out.homography = cv::Matx33d(Hm);
    const cv::Scalar table(rng.uniform(40, 120), rng.uniform(40, 100), rng.uniform(30, 90));
    cv::warpPerspective(sheet, img, Hm, cv::Size(W, H), cv::INTER_LINEAR, cv::BORDER_CONSTANT, table);
    out.truth = out.truth.transformed(out.homography);
  } else {
    img = sheet;
  }
  out.rgb = as_scanned(img, rng, opt.jpeg, out.jpeg_quality);
  out.truth = out.truth.normalised();
  return out;
}

}  // namespace ss::calib::sets
