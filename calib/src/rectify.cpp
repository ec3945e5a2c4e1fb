// Rectification: the fitted ellipse taken to the atlas's circle by the symmetric affine map,
// resampled, with the paper's colour estimated just outside the ellipse.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "ss/calib/calibrate.hpp"
#include "ss/core/image.hpp"

namespace ss::calib {

cv::Vec3b estimate_paper(const cv::Mat& rgb8, const Ellipse& e) {
  check_image(rgb8, "image", CV_8UC3);
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), s = std::sin(th);
  const double reach = 1.3 * e.a;
  const int x0 = std::max(0, static_cast<int>(e.cx - reach)), x1 = std::min(rgb8.cols - 1, static_cast<int>(e.cx + reach));
  const int y0 = std::max(0, static_cast<int>(e.cy - reach)), y1 = std::min(rgb8.rows - 1, static_cast<int>(e.cy + reach));
  const int step = std::max(1, static_cast<int>(e.a / 100));
  std::vector<std::uint8_t> ch[3];
  for (int y = y0; y <= y1; y += step) {
    for (int x = x0; x <= x1; x += step) {
      const double dx = x - e.cx, dy = y - e.cy;
      const double u = (c * dx + s * dy) / e.a, v = (-s * dx + c * dy) / e.b;
      const double q = std::sqrt(u * u + v * v);
      if (q < 1.08 || q > 1.3) continue;
      const cv::Vec3b p = rgb8.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) ch[k].push_back(p[k]);
    }
  }
  if (ch[0].size() < 16) return estimate_background(rgb8, e.center(), e.mean_radius());
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) {
    auto mid = ch[k].begin() + static_cast<std::ptrdiff_t>(ch[k].size() / 2);
    std::nth_element(ch[k].begin(), mid, ch[k].end());
    out[k] = *mid;
  }
  return out;
}

namespace {

cv::Point2d apply(const cv::Matx33d& H, double x, double y) {
  const cv::Vec3d q = H * cv::Vec3d(x, y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

// Atlas q -> sheet s = centre + R(th) diag(a, b)/R R(th)^T (q - ca), the symmetric affine map, then
// s -> scan p through H (when there is one); `e_scan` is the rim's image in the scan.
StyleAtlas rectify_through(const cv::Mat& rgb8, const Ellipse& e, const cv::Matx33d* H, const Ellipse& e_scan, int size,
                           int margin) {
  StyleAtlas atlas;
  atlas.background = estimate_paper(rgb8, e_scan);
  const double R = 0.5 * size;
  const int S = size + 2 * margin + 1;  // odd: the disc's centre on a pixel centre
  const double ca = 0.5 * (S - 1);
  // Downscale first (area average) when the ellipse is much larger than the atlas disc, so the
  // resampling does not alias; then the scan-to-atlas map in the downscaled frame.
  const double reach = e_scan.a * (1.0 + (margin + 2.0) / R) + 4;
  cv::Rect roi(static_cast<int>(std::floor(e_scan.cx - reach)), static_cast<int>(std::floor(e_scan.cy - reach)),
               static_cast<int>(2 * reach) + 2, static_cast<int>(2 * reach) + 2);
  roi &= cv::Rect(0, 0, rgb8.cols, rgb8.rows);
  check_arg(roi.area() > 0, "ellipse", cv::Point2d(e_scan.cx, e_scan.cy), "an ellipse overlapping the image");
  cv::Mat src = rgb8(roi);
  double sx = 1, sy = 1;
  if (e_scan.b > 1.5 * R) {
    const double f = 1.2 * R / e_scan.b;
    cv::Mat small;
    cv::resize(src, small, cv::Size(std::max(1, static_cast<int>(std::lround(src.cols * f))),
                                    std::max(1, static_cast<int>(std::lround(src.rows * f)))),
               0, 0, cv::INTER_AREA);
    sx = static_cast<double>(small.cols) / src.cols;
    sy = static_cast<double>(small.rows) / src.rows;
    src = small;
  }
  const double th = e.angle_deg * std::numbers::pi / 180, c = std::cos(th), s = std::sin(th);
  const cv::Matx22d Rot(c, -s, s, c);
  const cv::Matx22d M = Rot * cv::Matx22d(e.a / R, 0, 0, e.b / R) * Rot.t();
  cv::Mat mapx(S, S, CV_32F), mapy(S, S, CV_32F);
  for (int y = 0; y < S; ++y) {
    for (int x = 0; x < S; ++x) {
      const cv::Vec2d d = M * cv::Vec2d(x - ca, y - ca);
      cv::Point2d p(e.cx + d[0], e.cy + d[1]);
      if (H) p = apply(*H, p.x, p.y);
      mapx.at<float>(y, x) = static_cast<float>((p.x - roi.x + 0.5) * sx - 0.5);
      mapy.at<float>(y, x) = static_cast<float>((p.y - roi.y + 0.5) * sy - 0.5);
    }
  }
  const cv::Scalar bg(atlas.background[0], atlas.background[1], atlas.background[2]);
  cv::remap(src, atlas.rgb, mapx, mapy, cv::INTER_CUBIC, cv::BORDER_CONSTANT, bg);
  atlas.center = {ca, ca};
  atlas.radius = R;
  atlas.margin = margin;
  atlas.check();
  return atlas;
}

void check_rectify_args(const cv::Mat& rgb8, const Ellipse& e, int size, int margin) {
  check_image(rgb8, "image", CV_8UC3);
  check_arg(size >= 16 && size <= 8192, "size", size, "16 to 8192 px");
  check_arg(margin >= 0 && margin <= 1024, "margin", margin, "0 to 1024 px");
  check_arg(e.b >= 2 && std::isfinite(e.cx) && std::isfinite(e.cy), "ellipse", e.b, "semi-axes >= 2 px");
}

}  // namespace

StyleAtlas rectify(const cv::Mat& rgb8, const Ellipse& ein, int size, int margin) {
  const Ellipse e = ein.normalised();
  check_rectify_args(rgb8, e, size, margin);
  return rectify_through(rgb8, e, nullptr, e, size, margin);
}

StyleAtlas rectify(const cv::Mat& rgb8, const Ellipse& sheet_ellipse, const cv::Matx33d& image_from_sheet, int size,
                   int margin) {
  const Ellipse e = sheet_ellipse.normalised();
  check_rectify_args(rgb8, e, size, margin);
  const Ellipse e_scan = e.transformed(image_from_sheet).normalised();
  check_arg(e_scan.b >= 2 && std::isfinite(e_scan.cx), "ellipse", e_scan.b, "an image of the rim with semi-axes >= 2 px");
  return rectify_through(rgb8, e, &image_from_sheet, e_scan, size, margin);
}

}  // namespace ss::calib
