// calib_rim_view IMAGE CX CY R OUT.png [--curve cx,cy,a,b,angle_deg]... [--points x,y;x,y;...]
// [--range F] [--zoom Z] [--from DEG --to DEG] [--rows N]
//
// A polar unwrap of the image around (CX, CY) for checking and annotating a rim by eye: column =
// angle (0 at +x, clockwise on screen since y is down; 1 column per degree times the zoom),
// only the angles from --from to --to (default 0 to 360); row = radius from R(1 - F) (top) to R(1 + F) (bottom), Z rows per px. Faint grid lines every px
// of radius (stronger every 5 px, labelled every 10 px) and every 10 degrees (labelled every 30).
// Each --curve is drawn as a 1-row dot every 2 columns (colours in turn: green, magenta, cyan); each
// --points entry as a small cross. The rim, where visible, is a roughly horizontal band, so an
// annotation off the rim shows at once; reading the band's middle at an angle gives an annotation
// point (x = CX + rho cos(phi), y = CY + rho sin(phi)). --rows N cuts the unwrap into N strips stacked
// top to bottom.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/calib/calib.hpp"
#include "ss/core/core.hpp"

using ss::calib::Ellipse;

namespace {

std::vector<double> numbers(const std::string& s, char sep) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, sep)) v.push_back(std::stod(tok));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: calib_rim_view IMAGE CX CY R OUT.png [--curve cx,cy,a,b,deg]... "
                         "[--points x,y;x,y] [--range F] [--zoom Z] [--from DEG --to DEG] [--rows N]\n");
    return 2;
  }
  try {
    const cv::Mat rgb = ss::load_rgb8(argv[1]);
    const double cx = std::stod(argv[2]), cy = std::stod(argv[3]), R = std::stod(argv[4]);
    const std::string out = argv[5];
    double F = 0.12, Z = 4, deg0 = 0, deg1 = 360;
    int rows = 1;
    std::vector<std::pair<Ellipse, cv::Scalar>> curves;
    std::vector<cv::Point2d> pts;
    const cv::Scalar palette[3] = {{0, 255, 0}, {255, 0, 255}, {0, 255, 255}};
    for (int i = 6; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      const std::string v = argv[++i];
      if (a == "--range") F = std::stod(v);
      else if (a == "--zoom") Z = std::stod(v);
      else if (a == "--from") deg0 = std::stod(v);
      else if (a == "--rows") rows = std::stoi(v);
      else if (a == "--to") deg1 = std::stod(v);
      else if (a == "--points") {
        std::stringstream ss(v);
        std::string tok;
        while (std::getline(ss, tok, ';')) {
          const auto p = numbers(tok, ',');
          if (p.size() == 2) pts.emplace_back(p[0], p[1]);
        }
      } else if (a == "--curve") {
        const auto q = numbers(v, ',');
        if (q.size() != 5) throw std::invalid_argument("--curve needs cx,cy,a,b,deg");
        const cv::Scalar col = palette[curves.size() % 3];
        curves.push_back({Ellipse{q[0], q[1], q[2], q[3], q[4]}, col});
      } else {
        throw std::invalid_argument("unknown flag " + a);
      }
    }
    if (!(deg1 > deg0)) throw std::invalid_argument("--to must exceed --from");
    const int W = static_cast<int>(std::lround((deg1 - deg0) * Z)), H = static_cast<int>(std::lround(2 * F * R * Z)) + 1;
    const double rho0 = R * (1 - F);
    cv::Mat mapx(H, W, CV_32F), mapy(H, W, CV_32F);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const double phi = (deg0 + (x + 0.5) / Z) * std::numbers::pi / 180, rho = rho0 + y / Z;
        mapx.at<float>(y, x) = static_cast<float>(cx + rho * std::cos(phi));
        mapy.at<float>(y, x) = static_cast<float>(cy + rho * std::sin(phi));
      }
    }
    cv::Mat img;
    cv::remap(rgb, img, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    // Grid: radius lines (every px faint, every 5 px stronger), angle lines every 10 degrees.
    auto blend = [&](int x, int y, cv::Scalar c, double a) {
      if (x < 0 || y < 0 || x >= W || y >= H) return;
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>((1 - a) * p[k] + a * c[k]);
    };
    for (int ri = static_cast<int>(std::ceil(rho0)); ri <= static_cast<int>(rho0 + (H - 1) / Z); ++ri) {
      const int y = static_cast<int>(std::lround((ri - rho0) * Z));
      const double a = ri % 10 == 0 ? 0.6 : ri % 5 == 0 ? 0.35 : 0.12;
      for (int x = 0; x < W; ++x) blend(x, y, cv::Scalar(0, 120, 255), a);
      if (ri % 10 == 0) {
        for (int deg = 0; deg < 360; deg += 60) {
          cv::putText(img, std::to_string(ri), cv::Point(static_cast<int>((deg - deg0) * Z) + 2, y - 2), cv::FONT_HERSHEY_PLAIN,
                      0.8, cv::Scalar(0, 120, 255), 1);
        }
      }
    }
    for (int deg = static_cast<int>(std::ceil(deg0 / 10)) * 10; deg < deg1; deg += 10) {
      const int x = static_cast<int>(std::lround((deg - deg0) * Z));
      for (int y = 0; y < H; ++y) blend(x, y, cv::Scalar(255, 255, 255), deg % 30 == 0 ? 0.5 : 0.2);
      if (deg % 30 == 0) {
        cv::putText(img, std::to_string(deg), cv::Point(x + 2, 12), cv::FONT_HERSHEY_PLAIN, 0.9, cv::Scalar(255, 255, 255), 1);
      }
    }
    for (const auto& [e, col] : curves) {
      for (int x = 0; x < W; x += 2) {
        const double phi = (deg0 + (x + 0.5) / Z) * std::numbers::pi / 180;
        const cv::Point2d u(std::cos(phi), std::sin(phi));
        // Where the ray from (cx, cy) meets the curve: bisection on the curve's implicit side.
        const cv::Matx33d C = e.conic();
        auto side = [&](double rho) {
          const cv::Vec3d p(cx + rho * u.x, cy + rho * u.y, 1);
          return (p.t() * C * p)[0];
        };
        double lo = 0, hi = 3 * R;
        if (side(lo) * side(hi) > 0) continue;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          (side(mid) * side(lo) > 0 ? lo : hi) = mid;
        }
        const int y = static_cast<int>(std::lround((0.5 * (lo + hi) - rho0) * Z));
        blend(x, y, col, 1.0);
      }
    }
    for (const auto& p : pts) {
      const cv::Point2d d = p - cv::Point2d(cx, cy);
      double phi = std::atan2(d.y, d.x) * 180 / std::numbers::pi;
      if (phi < deg0) phi += 360;
      const cv::Point q(static_cast<int>(std::lround((phi - deg0) * Z)), static_cast<int>(std::lround((cv::norm(d) - rho0) * Z)));
      cv::drawMarker(img, q, cv::Scalar(255, 255, 0), cv::MARKER_CROSS, 7, 1);
    }
    // Split into `rows` strips stacked top to bottom (a long unwrap fits a screen), 2 px gaps.
    rows = std::clamp(rows, 1, 16);
    std::vector<cv::Mat> strips;
    for (int k = 0; k < rows; ++k) {
      const int xa = W * k / rows, xb = W * (k + 1) / rows;
      strips.push_back(img.colRange(xa, xb).clone());
      if (strips.back().cols != strips.front().cols) cv::copyMakeBorder(strips.back(), strips.back(), 0, 0, 0, strips.front().cols - strips.back().cols, cv::BORDER_CONSTANT);
      if (k + 1 < rows) strips.push_back(cv::Mat(2, strips.front().cols, CV_8UC3, cv::Scalar(255, 255, 255)));
    }
    cv::Mat stacked;
    cv::vconcat(strips, stacked);
    ss::write_image(out, stacked);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calib_rim_view: %s\n", e.what());
    return 1;
  }
  return 0;
}
