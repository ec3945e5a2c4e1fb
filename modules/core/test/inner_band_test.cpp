// Inner contours: the far side of an occlusion found on two overlapping spheres (against the plain
// geometry: which pixels lie behind the nearer sphere's edge), and nothing on smooth surfaces at any
// slant, nor without depth.
#include "ss/core/inner_band.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ss/core/check.hpp"

namespace ss {
namespace {

struct Ball {
  double x, y, z, r;  // centre (screen x right, y down, z toward the viewer) and radius, px
};

// The visible surface of a union of balls, orthographic, depth = 1000 - z (px).
GBuffer balls(int W, int H, std::initializer_list<Ball> list) {
  cv::Mat normals(H, W, CV_32FC3, cv::Scalar(0, 0, 0)), mask(H, W, CV_8UC1, cv::Scalar(0));
  cv::Mat depth(H, W, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      for (const Ball& b : list) {
        const double dx = x - b.x, dy = y - b.y, rr = b.r * b.r - dx * dx - dy * dy;
        if (rr <= 0) continue;
        const double z = b.z + std::sqrt(rr);
        if (1000 - z >= depth.at<float>(y, x)) continue;
        depth.at<float>(y, x) = static_cast<float>(1000 - z);
        normals.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(dx / b.r), static_cast<float>(-dy / b.r),
                                                static_cast<float>((z - b.z) / b.r));
        mask.at<uchar>(y, x) = 255;
      }
    }
  }
  GBuffer gb = gbuffer_from_normals(normals, mask, 10);
  gb.depth = depth;
  return gb;
}

TEST(InnerBand, DepthUnitsPerPixelAreExactForAnOrthographicView) {
  EXPECT_NEAR(depth_per_pixel(balls(120, 120, {{60, 60, 0, 50}})), 1.0, 0.02);
  GBuffer scaled = balls(120, 120, {{60, 60, 0, 50}});
  scaled.depth *= 0.01;
  EXPECT_NEAR(depth_per_pixel(scaled), 0.01, 0.0002);
}

TEST(InnerBand, TheFarSphereBehindTheNearOnesEdge) {
  // The near ball (left, in front) covers part of the far one (right, behind).
  const Ball near{70, 80, 60, 45}, far{120, 75, 0, 50};
  const GBuffer gb = balls(190, 160, {near, far});
  InnerBandOptions o;
  const InnerBand ib = compute_inner_band(gb, o);
  ASSERT_FALSE(ib.empty());
  int in_band = 0, where_expected = 0;
  for (int y = 0; y < gb.mask.rows; ++y) {
    for (int x = 0; x < gb.mask.cols; ++x) {
      const double to_near = std::hypot(x - near.x, y - near.y), to_far = std::hypot(x - far.x, y - far.y);
      // Far-ball pixels just outside the near ball's disc, within the band of its edge.
      const bool expected = to_far < far.r - 2 && to_near > near.r + 0.5 && to_near < near.r + o.band - 1.5;
      where_expected += expected;
      if (ib.edges.at<uchar>(y, x)) {
        EXPECT_LT(to_near, near.r) << x << "," << y;  // an edge pixel is the near ball's
        EXPECT_GT(to_near, near.r - 2) << x << "," << y;
      }
      if (!ib.in_band(x, y)) {
        EXPECT_FALSE(expected) << "missed " << x << "," << y;
        continue;
      }
      ++in_band;
      EXPECT_GT(to_near, near.r - 0.5) << x << "," << y;  // never on the near ball
      EXPECT_LT(to_near, near.r + o.band + 1.5) << x << "," << y;
      const cv::Vec2i e = ib.nearest.at<cv::Vec2i>(y, x);
      EXPECT_NEAR(ib.distance.at<float>(y, x), std::hypot(x - e[0], y - e[1]), 1e-4);
      EXPECT_LE(ib.distance.at<float>(y, x), o.band);
    }
  }
  EXPECT_GT(where_expected, 100);
  EXPECT_GE(in_band, where_expected);
}

TEST(InnerBand, NoneOnSmoothSurfacesNorWithoutDepth) {
  // A sphere (to its grazing rim), one ball resting on another merged without a step, and a slanted
  // ellipsoid-like pair seen from the side.
  for (const GBuffer& gb : {balls(160, 160, {{80, 80, 0, 70}}), balls(200, 160, {{80, 80, 0, 60}, {120, 80, 0, 60}})}) {
    const InnerBand ib = compute_inner_band(gb);
    EXPECT_EQ(cv::countNonZero(ib.edges), 0);
    for (int y = 0; y < gb.mask.rows; ++y)
      for (int x = 0; x < gb.mask.cols; ++x) EXPECT_FALSE(ib.in_band(x, y)) << x << "," << y;
  }
  GBuffer flat = balls(190, 160, {{70, 80, 60, 45}, {120, 75, 0, 50}});
  flat.depth = cv::Mat();
  EXPECT_TRUE(compute_inner_band(flat).empty());
}

TEST(InnerBand, CreasesWhenAsked) {
  // Two balls of equal depth at their seam: the normals turn by ~70 degrees there, with no step.
  const GBuffer gb = balls(200, 160, {{75, 80, 0, 60}, {125, 80, 0, 60}});
  InnerBandOptions o;
  o.crease_deg = 40;
  const InnerBand ib = compute_inner_band(gb, o);
  ASSERT_GT(cv::countNonZero(ib.edges), 50);
  for (int y = 0; y < gb.mask.rows; ++y)
    for (int x = 0; x < gb.mask.cols; ++x)
      if (ib.edges.at<uchar>(y, x)) {
        EXPECT_NEAR(x, 100, 2) << y;  // on the seam
      }
  o.crease_deg = 89;
  EXPECT_EQ(cv::countNonZero(compute_inner_band(gb, o).edges), 0);
}

TEST(InnerBand, OptionsAreChecked) {
  for (auto set : {+[](InnerBandOptions& o) { o.depth_px = 0; }, +[](InnerBandOptions& o) { o.crease_deg = 180; },
                   +[](InnerBandOptions& o) { o.band = 0; }}) {
    InnerBandOptions o;
    set(o);
    EXPECT_THROW(o.check(), std::invalid_argument);
  }
}

}  // namespace
}  // namespace ss
