#include "ss/metrics/source_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ss/core/check.hpp"
#include "ss/core/image_io.hpp"
#include "ss_testing/temp_dir.hpp"
#include "test_images.hpp"

namespace ss::metrics {
namespace {
using testing::full_region;

// Atlas: a horizontal grey ramp, grey = u. Output 20x10: the left half copies the atlas from
// (x + 5, y + 5), the right half from 40 px further right, so there is one seam column.
struct Constructed {
  cv::Mat atlas, source, out;
  Constructed() : atlas(30, 100, CV_8UC3), source(10, 20, CV_32SC2), out(10, 20, CV_8UC3) {
    for (int v = 0; v < atlas.rows; ++v)
      for (int u = 0; u < atlas.cols; ++u) atlas.at<cv::Vec3b>(v, u) = cv::Vec3b::all(uchar(u));
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 20; ++x) {
        const cv::Vec2i s(x + 5 + (x >= 10 ? 40 : 0), y + 5);
        source.at<cv::Vec2i>(y, x) = s;
        out.at<cv::Vec3b>(y, x) = atlas.at<cv::Vec3b>(s[1], s[0]);
      }
  }
};

TEST(SourceStats, ConstructedSeamHasTheHandComputedContrast) {
  const Constructed c;
  const SourceStats s = source_stats(c.source, c.out, full_region(c.out.size()),
                                     full_region(c.atlas.size()));
  EXPECT_EQ(s.pixels, 200);
  EXPECT_DOUBLE_EQ(s.mean_run_length, 10.0);  // two runs of 10 per row
  EXPECT_NEAR(s.atlas_share, 200.0 / 3000.0, 1e-12);
  // Coherent: 18 horizontal pairs per row with jump 1, 20 x 9 vertical pairs with jump 0.
  EXPECT_EQ(s.coherent_pairs, 180 + 180);
  EXPECT_EQ(s.seam_pairs, 10);
  EXPECT_NEAR(s.coherent_jump, 0.5, 1e-4);
  EXPECT_NEAR(s.seam_jump, 41.0, 1e-3);  // grey 14 next to grey 55
  EXPECT_NEAR(s.seam_contrast, 82.0, 0.05);
}

TEST(SourceStats, InvisibleSeamsHaveContrastOne) {
  // Same source map but the output is a smooth ramp x + y: the seam does not show.
  Constructed c;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) c.out.at<cv::Vec3b>(y, x) = cv::Vec3b::all(uchar(x + y));
  const SourceStats s = source_stats(c.source, c.out, full_region(c.out.size()));
  EXPECT_NEAR(s.coherent_jump, 1.0, 1e-4);
  EXPECT_NEAR(s.seam_contrast, 1.0, 1e-4);
  EXPECT_TRUE(std::isnan(s.atlas_share));          // no domain given
}

TEST(SourceStats, PixelMosaicHasShortRunsAndTheRegionIsRespected) {
  // Every pixel from a scattered place: runs of one, every pair a seam.
  cv::Mat source(8, 8, CV_32SC2), out(8, 8, CV_8UC3, cv::Scalar(7, 7, 7));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) source.at<cv::Vec2i>(y, x) = {(x * 13 + y * 7) % 50, (x * 5 + y * 11) % 40 + 3 * x};
  cv::Mat region = full_region(out.size());
  region.row(0).setTo(0);
  source.at<cv::Vec2i>(1, 1) = {-1, -1};
  const SourceStats s = source_stats(source, out, region);
  EXPECT_EQ(s.pixels, 7 * 8 - 1);
  EXPECT_DOUBLE_EQ(s.mean_run_length, 1.0);
  EXPECT_EQ(s.coherent_pairs, 0);
  EXPECT_TRUE(std::isnan(s.seam_contrast));
}

TEST(SourceStats, FileRoundTripAndRefusals) {
  ss::testing::TempDir dir;
  const Constructed c;
  cv::Mat src = c.source.clone();
  src.at<cv::Vec2i>(3, 4) = {-1, -1};
  src.at<cv::Vec2i>(0, 0) = {65535, 0};
  src.at<cv::Vec2i>(0, 1) = {0, 0};  // a real pixel, distinct from "none"
  const std::string path = dir.file("source.png");
  save_source_map(path, src);
  const cv::Mat back = load_source_map(path);
  ASSERT_EQ(back.type(), CV_32SC2);
  EXPECT_EQ(cv::norm(back.reshape(1), src.reshape(1), cv::NORM_INF), 0.0);
  // analogy_render --dump's source.png convention.
  const cv::Mat enc = encode_source_map(src);
  EXPECT_EQ(enc.at<cv::Vec3w>(0, 1), cv::Vec3w(0, 0, 65535));
  EXPECT_EQ(enc.at<cv::Vec3w>(3, 4), cv::Vec3w(0, 0, 0));
  EXPECT_EQ(enc.at<cv::Vec3w>(2, 2), cv::Vec3w(7, 7, 65535));
  src.at<cv::Vec2i>(0, 0) = {65536, 0};
  EXPECT_THROW(encode_source_map(src), std::invalid_argument);
  cv::Mat odd = enc.clone();
  odd.at<cv::Vec3w>(0, 0) = {3, 4, 0};
  write_image(dir.file("odd.png"), odd);
  EXPECT_THROW(load_source_map(dir.file("odd.png")), ss::InputError);
  EXPECT_THROW(decode_source_map(c.out), std::invalid_argument);
  EXPECT_THROW(source_stats(c.out, c.out, full_region(c.out.size())), std::invalid_argument);
}

TEST(SourceStats, AtlasDomainIsTheDiscPlusMargin) {
  StyleAtlas atlas;
  atlas.rgb = cv::Mat(41, 41, CV_8UC3, cv::Scalar(255, 255, 255));
  atlas.center = {20, 20};
  atlas.radius = 15;
  atlas.margin = 5;
  const cv::Mat d = atlas_domain(atlas);
  EXPECT_EQ(d.at<uchar>(20, 20), 255);
  EXPECT_EQ(d.at<uchar>(20, 0), 255);  // exactly radius + margin away
  EXPECT_EQ(d.at<uchar>(0, 0), 0);
  EXPECT_NEAR(cv::countNonZero(d), M_PI * 400, 60);
}

}  // namespace
}  // namespace ss::metrics
