#include "ss/metrics/fidelity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "test_images.hpp"

namespace ss::metrics {
namespace {
using testing::full_region;
using testing::noise_image;

TEST(Psnr, ConstantOffsetGivesTheAnalyticValue) {
  const cv::Mat a(20, 30, CV_8UC3, cv::Scalar(100, 120, 140));
  const cv::Mat b(20, 30, CV_8UC3, cv::Scalar(105, 125, 145));
  EXPECT_NEAR(psnr(a, b, full_region(a.size())), 20 * std::log10(255.0 / 5.0), 1e-9);
}

TEST(Psnr, KnownGaussianNoiseLevel) {
  const cv::Mat clean(200, 200, CV_8UC3, cv::Scalar(128, 128, 128));
  const cv::Mat noisy = noise_image(200, 200, 10.0, 7);
  // MSE = sigma^2 + 1/12 (rounding); PSNR = 10 log10(255^2 / 100.08) = 28.13 dB.
  EXPECT_NEAR(psnr(noisy, clean, full_region(clean.size())), 28.13, 0.15);
}

TEST(Psnr, OnlyTheRegionCounts) {
  cv::Mat a(10, 10, CV_8UC3, cv::Scalar(50, 50, 50)), b = a.clone();
  b(cv::Rect(0, 0, 5, 10)).setTo(cv::Scalar(250, 0, 0));
  cv::Mat right(10, 10, CV_8UC1, cv::Scalar(0));
  right(cv::Rect(5, 0, 5, 10)).setTo(255);
  EXPECT_TRUE(std::isinf(psnr(a, b, right)));
  EXPECT_LT(psnr(a, b, full_region(a.size())), 10);
  EXPECT_TRUE(std::isnan(psnr(a, b, cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)))));
}

TEST(Psnr, FloatAndByteImagesAgree) {
  const cv::Mat a = noise_image(16, 16, 30, 1), b = noise_image(16, 16, 30, 2);
  cv::Mat fa, fb;
  a.convertTo(fa, CV_32FC3, 1 / 255.0);
  b.convertTo(fb, CV_32FC3, 1 / 255.0);
  EXPECT_NEAR(psnr(a, b, full_region(a.size())), psnr(fa, fb, full_region(a.size())), 1e-4);
}

TEST(Psnr, RefusesMismatchedInputs) {
  const cv::Mat a(10, 10, CV_8UC3, cv::Scalar(0)), b(10, 11, CV_8UC3, cv::Scalar(0));
  EXPECT_THROW(psnr(a, b, full_region(a.size())), std::invalid_argument);
  EXPECT_THROW(psnr(a, a, full_region(b.size())), std::invalid_argument);
  EXPECT_THROW(psnr(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), a, full_region(a.size())), std::invalid_argument);
}

TEST(Ssim, IdenticalIsOneAndBlurredIsLower) {
  const cv::Mat a = noise_image(64, 64, 40, 3);
  cv::Mat blurred;
  cv::GaussianBlur(a, blurred, cv::Size(0, 0), 1.5);
  const cv::Mat r = full_region(a.size());
  EXPECT_NEAR(ssim(a, a, r), 1.0, 1e-6);
  const double s1 = ssim(a, blurred, r);
  cv::Mat more;
  cv::GaussianBlur(a, more, cv::Size(0, 0), 3.0);
  const double s2 = ssim(a, more, r);
  EXPECT_LT(s1, 0.6);
  EXPECT_LT(s2, s1);
  EXPECT_GT(s2, 0.0);
}

// Plain SSIM at interior pixels: an 11x11 Gaussian window (sigma 1.5), written out in loops.
TEST(Ssim, MatchesAPlainReferenceAtInteriorPixels) {
  const cv::Mat a = noise_image(24, 24, 40, 4), b = noise_image(24, 24, 25, 5, 120);
  std::vector<double> w1(11);
  double s = 0;
  for (int i = 0; i < 11; ++i) s += (w1[i] = std::exp(-(i - 5) * (i - 5) / (2 * 1.5 * 1.5)));
  for (double& v : w1) v /= s;
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
  cv::Mat region(24, 24, CV_8UC1, cv::Scalar(0));
  double expected = 0;
  int n = 0;
  for (int y = 5; y < 19; ++y) {
    for (int x = 5; x < 19; ++x) {
      double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
      for (int dy = -5; dy <= 5; ++dy)
        for (int dx = -5; dx <= 5; ++dx) {
          const double w = w1[dy + 5] * w1[dx + 5];
          const double u = a.at<cv::Vec3b>(y + dy, x + dx)[0], v = b.at<cv::Vec3b>(y + dy, x + dx)[0];
          mx += w * u; my += w * v; xx += w * u * u; yy += w * v * v; xy += w * u * v;
        }
      const double sx = xx - mx * mx, sy = yy - my * my, sxy = xy - mx * my;
      expected += (2 * mx * my + c1) * (2 * sxy + c2) / ((mx * mx + my * my + c1) * (sx + sy + c2));
      ++n;
      region.at<uchar>(y, x) = 255;
    }
  }
  EXPECT_NEAR(ssim(a, b, region), expected / n, 1e-4);
}

TEST(Ssim, OptionsAreChecked) {
  SsimOptions o;
  o.sigma = 0;
  EXPECT_THROW(o.check(), std::invalid_argument);
  o = {};
  o.k2 = -1;
  EXPECT_THROW(o.check(), std::invalid_argument);
  EXPECT_NO_THROW(SsimOptions{}.check());
}

}  // namespace
}  // namespace ss::metrics
