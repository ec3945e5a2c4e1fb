#include "ss/core/inner_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"

namespace ss {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Offsets within a disc of radius `band`, nearest first, row-major among equals.
std::vector<cv::Point> disc_offsets(int band) {
  std::vector<cv::Point> off;
  for (int dy = -band; dy <= band; ++dy) {
    for (int dx = -band; dx <= band; ++dx) {
      if ((dx != 0 || dy != 0) && dx * dx + dy * dy <= band * band) off.emplace_back(dx, dy);
    }
  }
  std::stable_sort(off.begin(), off.end(), [](cv::Point a, cv::Point b) { return a.dot(a) < b.dot(b); });
  return off;
}

struct Edge {
  cv::Point at;
  float depth;
  bool crease;  // a crease's edge (its far side by facing), else an occlusion's (by depth)
  float facing; // n_z of the edge pixel
};

}  // namespace

void InnerBandOptions::check() const {
  check_arg(std::isfinite(depth_px) && depth_px > 0 && depth_px <= 1e6, "depth_px", depth_px, "a depth step in (0, 1e6] px");
  check_arg(std::isfinite(crease_deg) && crease_deg >= 0 && crease_deg < 180, "crease_deg", crease_deg,
            "an angle in [0, 180) degrees (0 = off)");
  check_arg(band >= 1 && band <= 64, "band", band, "1 to 64 px");
}

double depth_per_pixel(const GBuffer& gb) {
  if (gb.depth.empty()) return 0;
  const int W = gb.mask.cols, H = gb.mask.rows;
  std::vector<double> ratios;
  float lo = kInf, hi = -kInf;
  int x0 = W, x1 = -1, y0 = H, y1 = -1;
  // n_x / n_z and n_y / n_z of the object pixels with n_z >= 0.5 (NaN elsewhere), a row at a time:
  // each pixel's quotients are shared by the pairs it is in.
  std::vector<float> rows(4 * static_cast<std::size_t>(W));
  float* slope_x = rows.data();
  float* slope_y = slope_x + W;
  float* next_x = slope_y + W;
  float* next_y = next_x + W;
  const auto slopes = [&](int y, float* sx, float* sy) {
    const auto* m = gb.mask.ptr<std::uint8_t>(y);
    const auto* n = gb.normals.ptr<cv::Vec3f>(y);
    for (int x = 0; x < W; ++x) {
      const bool usable = m[x] && n[x][2] >= 0.5f;
      sx[x] = usable ? n[x][0] / n[x][2] : std::numeric_limits<float>::quiet_NaN();
      sy[x] = usable ? n[x][1] / n[x][2] : std::numeric_limits<float>::quiet_NaN();
    }
  };
  if (H > 0) slopes(0, slope_x, slope_y);
  for (int y = 0; y < H; ++y) {
    const auto* m = gb.mask.ptr<std::uint8_t>(y);
    const auto* d = gb.depth.ptr<float>(y);
    const bool below = y + 1 < H;
    const auto* m_below = below ? gb.mask.ptr<std::uint8_t>(y + 1) : nullptr;
    const auto* d_below = below ? gb.depth.ptr<float>(y + 1) : nullptr;
    if (below) slopes(y + 1, next_x, next_y);
    for (int x = 0; x < W; ++x) {
      if (!m[x]) continue;
      lo = std::min(lo, d[x]);
      hi = std::max(hi, d[x]);
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      if (std::isnan(slope_x[x])) continue;  // n_z < 0.5
      // Depth grows away from the viewer: along +x by n_x / n_z per unit, along +y (down) by -n_y / n_z.
      if (x + 1 < W && m[x + 1] && !std::isnan(slope_x[x + 1])) {
        const double p = 0.5 * (slope_x[x] + slope_x[x + 1]);
        if (std::abs(p) >= 0.2) {
          const double r = (double(d[x + 1]) - d[x]) / p;
          if (r > 0 && std::isfinite(r)) ratios.push_back(r);
        }
      }
      if (below && m_below[x] && !std::isnan(next_y[x])) {
        const double p = -0.5 * (slope_y[x] + next_y[x]);
        if (std::abs(p) >= 0.2) {
          const double r = (double(d_below[x]) - d[x]) / p;
          if (r > 0 && std::isfinite(r)) ratios.push_back(r);
        }
      }
    }
    std::swap(slope_x, next_x);
    std::swap(slope_y, next_y);
  }
  if (ratios.size() >= 16) {
    const auto mid = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
    std::nth_element(ratios.begin(), mid, ratios.end());
    return *mid;
  }
  if (x1 < 0 || !(hi > lo)) return 0;
  return (double(hi) - lo) / std::max(1, std::max(x1 - x0, y1 - y0));
}

InnerBand compute_inner_band(const GBuffer& gb, const InnerBandOptions& o) {
  o.check();
  check_image(gb.mask, "gbuffer.mask", CV_8UC1);
  check_image(gb.normals, "gbuffer.normals", CV_32FC3);
  InnerBand out;
  out.options = o;
  const bool depth = !gb.depth.empty();
  if (!depth && o.crease_deg <= 0) return out;
  if (depth) check_arg(gb.depth.size() == gb.mask.size() && gb.depth.type() == CV_32FC1, "gbuffer.depth", gb.depth.size(), "CV_32FC1 of the mask's size");
  const int W = gb.mask.cols, H = gb.mask.rows;
  out.depth_scale = depth_per_pixel(gb);
  const double s = out.depth_scale;
  const double step = o.depth_px * s;  // depth units
  const double cos_crease = std::cos(o.crease_deg * std::numbers::pi / 180);
  auto object = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && gb.mask.at<std::uint8_t>(y, x) != 0; };
  auto D = [&](int x, int y) { return double(gb.depth.at<float>(y, x)); };
  out.edges = cv::Mat(H, W, CV_8UC1, cv::Scalar(0));
  std::vector<Edge> edges;
  std::vector<std::uint8_t> kind(static_cast<std::size_t>(W) * H, 0);  // 1 occlusion edge, 2 crease edge
  // Find the edges between each pixel and its right and lower neighbours.
  for (int y = 0; y < H; ++y) {
    const auto* row = gb.mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; ++x) {
      if (!row[x]) continue;
      for (int axis = 0; axis < 2; ++axis) {
        const int dx = axis == 0, dy = axis == 1;
        const int ax = x, ay = y, bx = x + dx, by = y + dy;
        if (!object(bx, by)) continue;
        bool occlusion = false;
        if (depth && s > 0) {
          const bool b_far = D(bx, by) > D(ax, ay);
          // p nearer, q farther; p - 1 beyond p, q + 1 beyond q along the axis.
          const int px = b_far ? ax : bx, py = b_far ? ay : by, qx = b_far ? bx : ax, qy = b_far ? by : ay;
          const int sx = b_far ? dx : -dx, sy = b_far ? dy : -dy;  // from p to q
          if (object(px - sx, py - sy) && object(qx + sx, qy + sy)) {
            const double near_miss = D(qx, qy) - (2 * D(px, py) - D(px - sx, py - sy));
            const double far_miss = (2 * D(qx, qy) - D(qx + sx, qy + sy)) - D(px, py);
            if (std::min(near_miss, far_miss) > step) {
              occlusion = true;
              kind[static_cast<std::size_t>(py) * W + px] = 1;
            }
          }
        }
        if (!occlusion && o.crease_deg > 0) {
          const cv::Vec3f na = gb.normals.at<cv::Vec3f>(ay, ax), nb = gb.normals.at<cv::Vec3f>(by, bx);
          if (na.dot(nb) < cos_crease) {
            const bool b_far = nb[2] <= na[2];  // the far side faces the viewer less; b on a tie
            const int ex = b_far ? ax : bx, ey = b_far ? ay : by;
            auto& k = kind[static_cast<std::size_t>(ey) * W + ex];
            if (k == 0) k = 2;
          }
        }
      }
    }
  }
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* row = kind.data() + static_cast<std::size_t>(y) * W;
    for (int x = 0; x < W; ++x) {
      const std::uint8_t k = row[x];
      if (!k) continue;
      out.edges.at<std::uint8_t>(y, x) = 255;
      edges.push_back({{x, y}, depth ? gb.depth.at<float>(y, x) : 0.f, k == 2, gb.normals.at<cv::Vec3f>(y, x)[2]});
    }
  }
  out.nearest = cv::Mat(H, W, CV_32SC2, cv::Scalar(-1, -1));
  out.distance = cv::Mat(H, W, CV_32FC1, cv::Scalar(kInf));
  const std::vector<cv::Point> offsets = disc_offsets(o.band);
  std::vector<float> lengths(offsets.size());
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    lengths[i] = static_cast<float>(std::sqrt(static_cast<double>(offsets[i].dot(offsets[i]))));
  }
  for (const Edge& e : edges) {
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const cv::Point& off = offsets[i];
      const cv::Point q = e.at + off;
      if (!object(q.x, q.y) || kind[static_cast<std::size_t>(q.y) * W + q.x] != 0) continue;
      const bool behind = e.crease ? gb.normals.at<cv::Vec3f>(q)[2] <= e.facing
                                   : double(gb.depth.at<float>(q)) > e.depth + 0.5 * step;
      if (!behind) continue;
      const float d = lengths[i];
      float& best = out.distance.at<float>(q);
      if (d < best) {
        best = d;
        out.nearest.at<cv::Vec2i>(q) = {e.at.x, e.at.y};
      }
    }
  }
  return out;
}

}  // namespace ss
