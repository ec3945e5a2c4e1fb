// The edge distances (edge_distance.hpp) against a brute-force search over every pixel: the rim
// anchor's e_q on random masks with holes, slits and objects cut by the image's border, and the
// band guide's B_a on discs inside and across the atlas image's edges.
#include "../src/edge_distance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fixtures.hpp"
#include "ss/core/rng.hpp"

namespace ss::synth {
namespace {

using detail::kFar;
using testing::random_mask;

// e_q by search: the smallest squared distance to an image pixel outside the object, kFar above
// max_squared (or with no such pixel).
int brute_edge(const cv::Mat& m, int x, int y, int max_squared) {
  int best = kFar;
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u)
      if (!m.at<uchar>(v, u)) best = std::min(best, (u - x) * (u - x) + (v - y) * (v - y));
  return best <= max_squared ? best : kFar;
}

void expect_rim_distances(const cv::Mat& m, double rim_anchor, const std::string& what) {
  const int reach = static_cast<int>(std::floor(rim_anchor));
  const int max_squared = static_cast<int>(std::floor(rim_anchor * rim_anchor));
  const std::vector<detail::RowSpan> rows = detail::object_rows(m);
  detail::ObjectEdgeDistance edges(m, rows, reach, max_squared);
  int wrong = 0, near = 0;
  for (int y = 0; y < m.rows; ++y) {
    const int* e = edges.row(y);
    for (int x = 0; x < m.cols; ++x) {
      if (!m.at<uchar>(y, x)) continue;
      const int want = brute_edge(m, x, y, max_squared);
      wrong += e[x] != want;
      near += want != kFar;
    }
  }
  EXPECT_EQ(wrong, 0) << what << ", rim_anchor " << rim_anchor;
  if (cv::countNonZero(m) < static_cast<int>(m.total())) {
    EXPECT_GT(near, 0) << what;  // the case has edges within reach
  }
}

TEST(EdgeDistance, RimAnchorDistancesMatchASearchOnRandomMasks) {
  Rng rng(31);
  for (int trial = 0; trial < 30; ++trial) {
    const int W = 12 + static_cast<int>(rng.below(40)), H = 12 + static_cast<int>(rng.below(40));
    const cv::Mat m = random_mask(rng, W, H);
    for (double r : {1.0, 2.5, 3.0, 7.99999999, 8.0}) expect_rim_distances(m, r, "trial " + std::to_string(trial));
  }
}

TEST(EdgeDistance, RimAnchorBorderIsNoEdgeAndFullMasksHaveNone) {
  // The object fills the image but for one pixel: distances run to that pixel only, not to the
  // image's border.
  cv::Mat m(9, 13, CV_8UC1, cv::Scalar(255));
  m.at<uchar>(4, 6) = 0;
  expect_rim_distances(m, 16.0, "one hole");
  detail::ObjectEdgeDistance one(m, detail::object_rows(m), 16, 256);
  EXPECT_EQ(one.row(0)[0], 4 * 4 + 6 * 6);
  EXPECT_EQ(one.row(4)[5], 1);
  // No outside pixel at all: every e_q is beyond reach.
  m.at<uchar>(4, 6) = 255;
  detail::ObjectEdgeDistance none(m, detail::object_rows(m), 8, 64);
  for (int y = 0; y < m.rows; ++y) {
    const int* e = none.row(y);
    for (int x = 0; x < m.cols; ++x) EXPECT_EQ(e[x], kFar) << x << ", " << y;
  }
}

TEST(EdgeDistance, RowsComeInAnyOrder) {
  Rng rng(32);
  const cv::Mat m = random_mask(rng, 40, 30);
  detail::ObjectEdgeDistance edges(m, detail::object_rows(m), 3, 9);
  for (int y : {17, 3, 29, 0, 17, 12}) {
    const int* e = edges.row(y);
    for (int x = 0; x < m.cols; ++x) {
      if (!m.at<uchar>(y, x)) continue;
      EXPECT_EQ(e[x], brute_edge(m, x, y, 9)) << x << ", " << y;
    }
  }
}

TEST(EdgeDistance, DiscDistancesMatchASearch) {
  // Discs inside the atlas image, across its edges and a corner, at pixel centres and between them.
  struct Case {
    int W, H;
    double cx, cy, r;
    int reach;
  };
  for (const Case& c : {Case{41, 41, 20, 20, 16, 6}, Case{40, 37, 19.5, 18.25, 15.3, 4}, Case{30, 30, 3, 26, 10, 5},
                        Case{33, 25, 0, 0, 12.5, 30}, Case{20, 20, 9.5, 9.5, 0.4, 3}, Case{30, 30, 14, 14, 5, 4}}) {
    StyleAtlas a;
    a.rgb = cv::Mat(c.H, c.W, CV_8UC3, cv::Scalar(0, 0, 0));
    a.center = {c.cx, c.cy};
    a.radius = c.r;
    const cv::Mat b = detail::distance_outside_disc(a, c.reach);
    ASSERT_EQ(b.type(), CV_32F);
    ASSERT_EQ(b.size(), a.rgb.size());
    auto in_disc = [&](int x, int y) { return std::hypot(x - c.cx, y - c.cy) <= c.r; };
    int wrong = 0;
    for (int y = 0; y < c.H; ++y) {
      for (int x = 0; x < c.W; ++x) {
        float want = 0.f;
        if (!in_disc(x, y)) {
          int best = kFar;
          for (int v = 0; v < c.H; ++v)
            for (int u = 0; u < c.W; ++u)
              if (in_disc(u, v)) best = std::min(best, (u - x) * (u - x) + (v - y) * (v - y));
          want = best <= c.reach * c.reach ? static_cast<float>(std::sqrt(static_cast<double>(best)))
                                           : static_cast<float>(c.reach + 1);
        }
        wrong += b.at<float>(y, x) != want;
      }
    }
    EXPECT_EQ(wrong, 0) << "disc at (" << c.cx << ", " << c.cy << ") r " << c.r << " reach " << c.reach;
  }
}

}  // namespace
}  // namespace ss::synth
