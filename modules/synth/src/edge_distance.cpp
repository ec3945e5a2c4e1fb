#include "edge_distance.hpp"

#include <cmath>
#include <cstdint>

namespace ss::synth::detail {

void EdgeList::stamp_row(int y, int lo, int hi, int reach, int max_squared, int* row) const {
  const int rows = static_cast<int>(row_start_.size()) - 1;
  for (int r = std::max(0, y - reach); r <= std::min(rows - 1, y + reach); ++r) {
    const int dy2 = (r - y) * (r - y);
    for (int i = row_start_[static_cast<std::size_t>(r)]; i < row_start_[static_cast<std::size_t>(r) + 1]; ++i) {
      const int bx = columns_[static_cast<std::size_t>(i)];
      for (int x = std::max(lo, bx - reach); x <= std::min(hi, bx + reach); ++x) {
        const int e = dy2 + (x - bx) * (x - bx);
        if (e <= max_squared && e < row[x]) row[x] = e;
      }
    }
  }
}

namespace {

// The outside pixels beside the object, searched in the rows' object columns widened by one (rows
// y-1 .. y+1).
EdgeList outside_edges(const cv::Mat& mask, const std::vector<RowSpan>& rows) {
  const int W = mask.cols, H = mask.rows;
  // Pixels beyond the image count as outside here, so that the image border is no edge.
  auto outside = [&](int x, int y) { return x < 0 || y < 0 || x >= W || y >= H || !mask.at<std::uint8_t>(y, x); };
  auto columns = [&](int y) {
    int lo = W, hi = -1;
    for (int r = std::max(0, y - 1); r <= std::min(H - 1, y + 1); ++r) {
      const RowSpan s = rows[static_cast<std::size_t>(r)];
      if (s.empty()) continue;
      lo = std::min(lo, s.first - 1);
      hi = std::max(hi, s.last + 1);
    }
    return std::pair{std::max(0, lo), std::min(W - 1, hi)};
  };
  return EdgeList(H, outside, columns);
}

}  // namespace

ObjectEdgeDistance::ObjectEdgeDistance(const cv::Mat& mask, const std::vector<RowSpan>& rows, int reach,
                                       int max_squared)
    : rows_(rows), reach_(reach), max_squared_(max_squared), edges_(outside_edges(mask, rows)),
      row_(static_cast<std::size_t>(mask.cols), 0) {}

const int* ObjectEdgeDistance::row(int y) {
  const RowSpan s = rows_[static_cast<std::size_t>(y)];
  if (!s.empty()) {
    std::fill(row_.begin() + s.first, row_.begin() + s.last + 1, kFar);
    edges_.stamp_row(y, s.first, s.last, reach_, max_squared_, row_.data());
  }
  return row_.data();
}

cv::Mat distance_outside_disc(const StyleAtlas& atlas, int reach) {
  const int W = atlas.rgb.cols, H = atlas.rgb.rows;
  std::vector<std::uint8_t> disc(static_cast<std::size_t>(W) * H);
  // The disc is hypot(dx, dy) <= radius. hypot (200 instructions) is asked only where dx^2 + dy^2
  // lies within a relative 1e-9 of radius^2: elsewhere the squares decide it the same way, as
  // hypot is within an ulp of the true distance.
  const double r = atlas.radius, inside = r > 0 ? r * r * (1 - 1e-9) : -1, outside = r > 0 ? r * r * (1 + 1e-9) : -1;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const double dx = x - atlas.center.x, dy = y - atlas.center.y, d2 = dx * dx + dy * dy;
      disc[static_cast<std::size_t>(y) * W + x] = d2 < inside || (!(d2 > outside) && std::hypot(dx, dy) <= r);
    }
  }
  auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && disc[static_cast<std::size_t>(y) * W + x]; };
  const EdgeList edge(H, in, [&](int) { return std::pair{0, W - 1}; });
  cv::Mat b(H, W, CV_32F);
  const float far = static_cast<float>(reach + 1);
  std::vector<int> e(static_cast<std::size_t>(W));
  for (int y = 0; y < H; ++y) {
    std::fill(e.begin(), e.end(), kFar);
    edge.stamp_row(y, 0, W - 1, reach, reach * reach, e.data());
    for (int x = 0; x < W; ++x) {
      b.at<float>(y, x) = in(x, y) ? 0.f : e[x] != kFar ? static_cast<float>(std::sqrt(static_cast<double>(e[x]))) : far;
    }
  }
  return b;
}

}  // namespace ss::synth::detail
