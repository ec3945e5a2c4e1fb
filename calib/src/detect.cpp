// Candidate spheres: a gradient-direction Hough vote for centres, then, per centre, the radius
// whose circle has the most of its circumference covered by radially aligned edges.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"

namespace ss::calib::detail {

namespace {

struct EdgePixel {
  float x, y, dx, dy, mag;
};

// Colour edges of a small float RGB image: Di Zenzo gradient of blurred Lab, thinned by
// non-maximum suppression along the gradient, the strongest ~12% kept.
std::vector<EdgePixel> colour_edges(const cv::Mat& small_rgb8) {
  cv::Mat f, lab;
  small_rgb8.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(f, lab, cv::COLOR_RGB2Lab);
  cv::GaussianBlur(lab, lab, cv::Size(0, 0), 1.2);
  cv::Mat gx, gy;
  cv::Sobel(lab, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(lab, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  const int H = lab.rows, W = lab.cols;
  cv::Mat mag(H, W, CV_32F), ux(H, W, CV_32F), uy(H, W, CV_32F);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const cv::Vec3f a = gx.at<cv::Vec3f>(y, x), b = gy.at<cv::Vec3f>(y, x);
      const double gxx = a.dot(a), gyy = b.dot(b), gxy = a.dot(b);
      const double lam = 0.5 * (gxx + gyy + std::sqrt((gxx - gyy) * (gxx - gyy) + 4 * gxy * gxy));
      const double th = 0.5 * std::atan2(2 * gxy, gxx - gyy);
      mag.at<float>(y, x) = static_cast<float>(std::sqrt(lam));
      ux.at<float>(y, x) = static_cast<float>(std::cos(th));
      uy.at<float>(y, x) = static_cast<float>(std::sin(th));
    }
  }
  std::vector<EdgePixel> edges;
  for (int y = 1; y < H - 1; ++y) {
    for (int x = 1; x < W - 1; ++x) {
      const float m = mag.at<float>(y, x);
      if (m < 0.5f) continue;
      const int ox = static_cast<int>(std::lround(ux.at<float>(y, x)));
      const int oy = static_cast<int>(std::lround(uy.at<float>(y, x)));
      if (m < mag.at<float>(y + oy, x + ox) || m < mag.at<float>(y - oy, x - ox)) continue;
      edges.push_back({float(x), float(y), ux.at<float>(y, x), uy.at<float>(y, x), m});
    }
  }
  const std::size_t keep = std::max<std::size_t>(64, static_cast<std::size_t>(0.12 * W * H));
  if (edges.size() > keep) {
    std::nth_element(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(keep), edges.end(),
                     [](const EdgePixel& a, const EdgePixel& b) {
                       if (a.mag != b.mag) return a.mag > b.mag;
                       return a.y != b.y ? a.y < b.y : a.x < b.x;  // total order: same result anywhere
                     });
    edges.resize(keep);
  }
  return edges;
}

// The region that differs from the paper, as an 8-bit RGB image (white on black) whose edges are
// the region's outline only: the paper's colour is the median of the image's border frame, the
// region is Otsu's threshold on the Lab distance to it, closed. Strokes inside the sphere
// (concentric hatching that out-votes the rim in the colour-edge vote) are gone from it. Empty
// when no region stands out from the paper (a blank or uniformly noisy sheet).
cv::Mat region_image(const cv::Mat& small_rgb8) {
  cv::Mat f, lab;
  small_rgb8.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(f, lab, cv::COLOR_RGB2Lab);
  cv::GaussianBlur(lab, lab, cv::Size(0, 0), 1.5);
  const int H = lab.rows, W = lab.cols;
  const int fr = std::max(2, static_cast<int>(0.03 * std::min(W, H)));
  std::vector<float> ch[3];
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (y >= fr && y < H - fr && x >= fr && x < W - fr) continue;
      const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
      for (int k = 0; k < 3; ++k) ch[k].push_back(v[k]);
    }
  }
  cv::Vec3f paper;
  for (int k = 0; k < 3; ++k) {
    auto mid = ch[k].begin() + static_cast<std::ptrdiff_t>(ch[k].size() / 2);
    std::nth_element(ch[k].begin(), mid, ch[k].end());
    paper[k] = *mid;
  }
  cv::Mat dist8(H, W, CV_8U);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const cv::Vec3f d = lab.at<cv::Vec3f>(y, x) - paper;
      dist8.at<uchar>(y, x) = cv::saturate_cast<uchar>(2.0 * std::sqrt(d.dot(d)));
    }
  }
  cv::Mat mask;
  const double t = cv::threshold(dist8, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  if (t < 10) return {};
  const int k = std::max(5, (std::min(W, H) / 40) | 1);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  cv::Mat out;
  cv::merge(std::vector<cv::Mat>{mask, mask, mask}, out);
  return out;
}

}  // namespace

namespace {

// Circle candidates from the colour edges of `small`: centre votes along the edges' gradients, then
// per centre peak the radius with the best angular coverage; scan px, strongest first.
std::vector<Candidate> hough_candidates(const cv::Mat& small, double sx, double sy, int rmin, int rmax, int max_candidates) {
  const int W = small.cols, H = small.rows;
  const int short_side = std::min(W, H);
  const std::vector<EdgePixel> edges = colour_edges(small);
  // Centre votes along both directions of every edge's gradient.
  cv::Mat acc = cv::Mat::zeros(H, W, CV_32F);
  for (const auto& e : edges) {
    for (int sgn : {-1, 1}) {
      for (int r = rmin; r <= rmax; ++r) {
        const int x = static_cast<int>(std::lround(e.x + sgn * r * e.dx));
        const int y = static_cast<int>(std::lround(e.y + sgn * r * e.dy));
        if (x < 0 || y < 0 || x >= W || y >= H) break;
        acc.at<float>(y, x) += 1.0f;
      }
    }
  }
  cv::GaussianBlur(acc, acc, cv::Size(0, 0), 1.5);

  // Centre peaks, strongest first, each suppressing its neighbourhood.
  const int suppress = std::max(3, static_cast<int>(0.03 * short_side));
  std::vector<cv::Point> peaks;
  cv::Mat work = acc.clone();
  for (int k = 0; k < 3 * max_candidates; ++k) {
    double mx;
    cv::Point at;
    cv::minMaxLoc(work, nullptr, &mx, nullptr, &at);
    if (mx <= 0) break;
    peaks.push_back(at);
    cv::circle(work, at, suppress, cv::Scalar(0), cv::FILLED);
  }

  // Per centre, the radius with the best angular coverage by aligned edges.
  constexpr int kBins = 120;
  std::vector<Candidate> out;
  for (const cv::Point& c : peaks) {
    std::vector<float> cov(static_cast<std::size_t>(rmax + 2) * kBins, 0.0f);
    for (const auto& e : edges) {
      const double dx = e.x - c.x, dy = e.y - c.y;
      const double d = std::hypot(dx, dy);
      if (d < rmin - 1 || d > rmax + 1 || d == 0) continue;
      if (std::abs(dx * e.dx + dy * e.dy) / d < 0.9) continue;
      const double ang = std::atan2(dy, dx) + std::numbers::pi;
      const int bin = std::min(kBins - 1, static_cast<int>(ang / (2 * std::numbers::pi) * kBins));
      const int ri = static_cast<int>(std::lround(d));
      for (int r = std::max(0, ri - 1); r <= std::min(rmax + 1, ri + 1); ++r) {
        float& v = cov[r * kBins + bin];
        v = std::max(v, e.mag);
      }
    }
    int best_r = 0;
    double best_n = 0;
    for (int r = rmin; r <= rmax; ++r) {
      double n = 0;
      for (int b = 0; b < kBins; ++b) n += cov[r * kBins + b];
      if (n > best_n) {
        best_n = n;
        best_r = r;
      }
    }
    if (best_n == 0) continue;
    const cv::Point2d centre((c.x + 0.5) * sx - 0.5, (c.y + 0.5) * sy - 0.5);
    out.push_back({centre, best_r * 0.5 * (sx + sy), best_n / kBins});
  }
  std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  // Merge near-duplicates (the same circle seen from neighbouring centre peaks).
  std::vector<Candidate> distinct;
  for (const auto& c : out) {
    bool dup = false;
    for (const auto& d : distinct) {
      const double r = std::max(c.radius, d.radius);
      if (cv::norm(c.center - d.center) < 0.12 * r && std::abs(c.radius - d.radius) < 0.12 * r) dup = true;
    }
    if (!dup) distinct.push_back(c);
    if (static_cast<int>(distinct.size()) >= max_candidates) break;
  }
  return distinct;
}

}  // namespace

std::vector<Candidate> find_candidates(const cv::Mat& rgb8, double min_radius_frac, int max_candidates) {
  const double scale = std::min(1.0, 384.0 / std::max(rgb8.cols, rgb8.rows));
  cv::Mat small;
  if (scale < 1.0) {
    cv::resize(rgb8, small, cv::Size(), scale, scale, cv::INTER_AREA);
  } else {
    small = rgb8;
  }
  const double sx = static_cast<double>(rgb8.cols) / small.cols, sy = static_cast<double>(rgb8.rows) / small.rows;
  const int short_side = std::min(small.cols, small.rows);
  const int rmin = std::max(5, static_cast<int>(min_radius_frac * short_side));
  const int rmax = std::max(rmin + 2, static_cast<int>(0.6 * short_side));
  std::vector<Candidate> out = hough_candidates(small, sx, sy, rmin, rmax, max_candidates);
  // The best circle of the region that differs from the paper, as one more candidate (first, so
  // that it is always examined; the ranking after tracking decides).
  const cv::Mat region = region_image(small);
  if (!region.empty()) {
    cv::Mat m;
    cv::extractChannel(region, m, 0);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    std::vector<cv::Point2d> pts;
    for (const auto& c : contours) {
      for (const auto& p : c) {
        if (p.x > 0 && p.y > 0 && p.x < small.cols - 1 && p.y < small.rows - 1) pts.emplace_back(p.x, p.y);
      }
    }
    const auto in = ransac_circle(pts, 1.5, 500);
    if (in.size() >= 24) {
      std::vector<cv::Point2d> sub;
      for (int i : in) sub.push_back(pts[i]);
      const Ellipse e = fit_circle_lsq(sub);
      if (e.a >= rmin && e.a <= rmax) {
        const cv::Point2d centre((e.cx + 0.5) * sx - 0.5, (e.cy + 0.5) * sy - 0.5);
        out.insert(out.begin(), {centre, e.a * 0.5 * (sx + sy), out.empty() ? 1.0 : out.front().score});
        if (static_cast<int>(out.size()) > max_candidates + 1) out.pop_back();
      }
    }
  }
  return out;
}

}  // namespace ss::calib::detail
