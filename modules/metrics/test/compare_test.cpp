#include "ss/metrics/compare.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "ss/metrics/region.hpp"
#include "test_images.hpp"

namespace ss::metrics {
namespace {
using testing::noise_image;

GBuffer sphere_gbuffer(int w, double r, int band = 6) {
  cv::Mat normals(w, w, CV_32FC3, cv::Scalar(0, 0, 0)), mask(w, w, CV_8UC1, cv::Scalar(0));
  const double c = (w - 1) / 2.0;
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) {
      const double nx = (x - c) / r, ny = -(y - c) / r, rr = nx * nx + ny * ny;
      if (rr >= 1.0) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(nx), float(ny), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  return gbuffer_from_normals(normals, mask, band);
}

TEST(Compare, IdenticalImagesScorePerfectlyInBothRegions) {
  const GBuffer gb = sphere_gbuffer(64, 24);
  const cv::Mat truth = noise_image(64, 64, 30, 1);
  const Scores s = compare(truth, truth, gb);
  for (const RegionScores* r : {&s.object, &s.band}) {
    EXPECT_GT(r->pixels, 100);
    EXPECT_EQ(r->tone_error, 0.0);
    EXPECT_EQ(r->band_energy_distance, 0.0);
    EXPECT_EQ(r->orientation_distance, 0.0);
    EXPECT_EQ(r->patch_distance, 0.0);
    EXPECT_TRUE(std::isinf(r->psnr));
    EXPECT_NEAR(r->ssim, 1.0, 1e-6);
    EXPECT_FALSE(r->source.has_value());
  }
  EXPECT_EQ(s.object.pixels, cv::countNonZero(gb.mask));
  EXPECT_EQ(s.band.pixels, cv::countNonZero(band_region(gb)));
}

TEST(Compare, RegionsAreMeasuredSeparately) {
  const GBuffer gb = sphere_gbuffer(64, 24);
  const cv::Mat truth = noise_image(64, 64, 30, 2);
  // Damage only the band: the object's scores stay perfect, the band's fall.
  cv::Mat out = truth.clone();
  out.setTo(cv::Scalar(0, 0, 0), band_region(gb));
  const Scores s = compare(out, truth, gb);
  EXPECT_TRUE(std::isinf(s.object.psnr));
  EXPECT_GT(s.band.tone_error, 100.0);
  EXPECT_LT(s.band.psnr, 10.0);
  EXPECT_GT(s.band.patch_distance, 50.0);
  // A blurred object: tone nearly kept, texture and SSIM lost.
  cv::Mat blurred;
  cv::GaussianBlur(truth, blurred, cv::Size(0, 0), 2.0);
  const Scores b = compare(blurred, truth, gb);
  EXPECT_LT(b.object.tone_error, 5.0);
  EXPECT_GT(b.object.band_energy_distance, 0.7);
  EXPECT_LT(b.object.ssim, 0.5);
  EXPECT_GT(b.object.patch_distance, 20.0);
}

TEST(Compare, WithASourceMapAndJson) {
  const GBuffer gb = sphere_gbuffer(40, 14);
  const cv::Mat truth = noise_image(40, 40, 20, 3);
  cv::Mat source(40, 40, CV_32SC2, cv::Scalar(-1, -1));
  source.setTo(cv::Scalar(0, 0), gb.mask);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      if (gb.mask.at<uchar>(y, x)) source.at<cv::Vec2i>(y, x) = {x, y};
  const cv::Mat domain(50, 50, CV_8UC1, cv::Scalar(255));
  const Scores s = compare(truth, truth, gb, source, domain);
  ASSERT_TRUE(s.object.source.has_value());
  EXPECT_EQ(s.object.source->pixels, s.object.pixels);
  EXPECT_EQ(s.object.source->seam_pairs, 0);
  EXPECT_NEAR(s.object.source->atlas_share, double(s.object.pixels) / 2500.0, 1e-12);
  EXPECT_EQ(s.band.source->pixels, 0);

  const nlohmann::json j = to_json(s);
  EXPECT_TRUE(j["object"]["psnr"].is_null());  // +inf
  EXPECT_DOUBLE_EQ(j["object"]["ssim"].get<double>(), s.object.ssim);
  EXPECT_EQ(j["band"]["pixels"].get<std::int64_t>(), s.band.pixels);
  EXPECT_TRUE(j["object"]["source"]["seam_contrast"].is_null());
  EXPECT_DOUBLE_EQ(j["object"]["source"]["mean_run_length"].get<double>(), s.object.source->mean_run_length);
}

TEST(Compare, AMaskAloneGivesTheSameRegions) {
  const GBuffer gb = sphere_gbuffer(48, 18, 5);
  const GBuffer from_mask = gbuffer_from_mask(gb.mask, 5);
  EXPECT_EQ(cv::norm(object_region(gb), object_region(from_mask), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(band_region(gb), band_region(from_mask), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(band_region(from_mask)), 0);
  EXPECT_THROW(gbuffer_from_mask(cv::Mat(4, 4, CV_8UC3, cv::Scalar(0)), 5), std::invalid_argument);
}

TEST(Compare, RefusesMismatches) {
  const GBuffer gb = sphere_gbuffer(32, 10);
  const cv::Mat a = noise_image(32, 32, 10, 4), small = noise_image(31, 32, 10, 4);
  EXPECT_THROW(compare(small, a, gb), std::invalid_argument);
  EXPECT_THROW(compare(a, small, gb), std::invalid_argument);
  cv::Mat f;
  a.convertTo(f, CV_32FC3, 1 / 255.0);
  EXPECT_THROW(compare(a, f, gb), std::invalid_argument);
  CompareOptions o;
  o.patches.patch = 4;
  EXPECT_THROW(compare(a, a, gb, o), std::invalid_argument);
  GBuffer no_band = gb;
  no_band.nearest.release();
  EXPECT_THROW(compare(a, a, no_band), std::invalid_argument);
  EXPECT_THROW(compare(a, a, gb, cv::Mat(32, 32, CV_32SC1, cv::Scalar(0)), cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace ss::metrics
