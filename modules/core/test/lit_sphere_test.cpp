#include "ss/core/lit_sphere.hpp"

#include "ss/core/bilinear.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ss {
namespace {

TEST(LitSphere, SphereTargetReproducesTheAtlasAtIntegerPositions) {
  // An atlas whose disc has radius 20; a target sphere of the same radius at inset 1 maps each
  // target pixel exactly onto an atlas pixel, so the lit sphere is a copy of the disc.
  cv::Mat img(61, 61, CV_8UC3);
  cv::randu(img, 0, 256);
  const StyleAtlas atlas = StyleAtlas::from_image(img, 30, 30, 20, 10, cv::Vec3b(1, 2, 3));
  cv::Mat normals(41, 41, CV_32FC3, cv::Scalar(0, 0, 0)), mask(41, 41, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) {
      const double nx = (x - 20) / 20.0, ny = -(y - 20) / 20.0, rr = nx * nx + ny * ny;
      if (rr >= 1) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(nx), float(ny), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  const GBuffer gb = gbuffer_from_normals(normals, mask, 0);
  const cv::Mat lit = lit_sphere(atlas, gb, 1.0, cv::Vec3b(9, 9, 9));
  int mismatches = 0;
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) {
      if (!mask.at<uchar>(y, x)) {
        EXPECT_EQ(lit.at<cv::Vec3b>(y, x), cv::Vec3b(9, 9, 9));
        continue;
      }
      mismatches += lit.at<cv::Vec3b>(y, x) != atlas.rgb.at<cv::Vec3b>(y + 10, x + 10);
    }
  EXPECT_EQ(mismatches, 0);
  // In row bands on threads, at an inset that reads between atlas pixels: the same bytes.
  const cv::Mat between = lit_sphere(atlas, gb, 0.83, cv::Vec3b(9, 9, 9));
  for (const int threads : {2, 3, 64}) {
    EXPECT_EQ(cv::norm(lit_sphere(atlas, gb, 0.83, cv::Vec3b(9, 9, 9), threads), between, cv::NORM_INF), 0) << threads;
  }
  EXPECT_THROW(lit_sphere(atlas, gb, 0.0, {}), std::invalid_argument);
}

// lit_sphere writes sample_bilinear's arithmetic out: the same bytes as it, pixel by pixel, over
// normals that read between atlas pixels, at its edges and beyond them (clamped), at several insets.
TEST(LitSphere, GivesSampleBilinearsBytesAtEveryNormal) {
  cv::Mat img(37, 45, CV_8UC3);
  cv::randu(img, 0, 256);
  const StyleAtlas atlas = StyleAtlas::from_image(img, 22.3, 18.6, 17.5, 0, cv::Vec3b(1, 2, 3));
  cv::Mat normals(90, 110, CV_32FC3), mask(90, 110, CV_8UC1, cv::Scalar(255));
  cv::randu(normals, -1.3, 1.3);  // beyond the unit disc too: the taps clamp to the image
  GBuffer gb;
  gb.normals = normals;
  gb.mask = mask;
  for (int y = 0; y < 90; y += 3) mask.row(y).setTo(0);
  for (const double inset : {1.0, 0.97, 0.61}) {
    const cv::Mat lit = lit_sphere(atlas, gb, inset, cv::Vec3b(9, 8, 7));
    int mismatches = 0;
    for (int y = 0; y < lit.rows; ++y) {
      for (int x = 0; x < lit.cols; ++x) {
        const cv::Vec3b expect = mask.at<uchar>(y, x)
                                     ? sample_bilinear(atlas.rgb, atlas.normal_to_pixel(cv::Vec3d(normals.at<cv::Vec3f>(y, x)), inset))
                                     : cv::Vec3b(9, 8, 7);
        mismatches += lit.at<cv::Vec3b>(y, x) != expect;
      }
    }
    EXPECT_EQ(mismatches, 0) << inset;
  }
}

// Normals that land on halves of atlas pixels: the mix lands exactly on .5 where the taps' sum is
// odd (two taps) or 2 mod 4 (four), where the rounding goes up; and beyond the image (clamped).
TEST(LitSphere, GivesSampleBilinearsBytesOnTiesToo) {
  cv::Mat img(45, 45, CV_8UC3);
  cv::randu(img, 0, 256);
  const StyleAtlas atlas = StyleAtlas::from_image(img, 22, 22, 16, 0, cv::Vec3b(1, 2, 3));
  cv::Mat normals(84, 84, CV_32FC3), mask(84, 84, CV_8UC1, cv::Scalar(255));
  for (int y = 0; y < 84; ++y) {
    for (int x = 0; x < 84; ++x) normals.at<cv::Vec3f>(y, x) = cv::Vec3f((x - 42) / 32.f, (y - 42) / 32.f, 0.5f);
  }
  GBuffer gb;
  gb.normals = normals;
  gb.mask = mask;
  const cv::Mat lit = lit_sphere(atlas, gb, 1.0, cv::Vec3b(9, 8, 7));
  int mismatches = 0, ties = 0, outside = 0;
  for (int y = 0; y < lit.rows; ++y) {
    for (int x = 0; x < lit.cols; ++x) {
      const cv::Point2d p = atlas.normal_to_pixel(cv::Vec3d(normals.at<cv::Vec3f>(y, x)), 1.0);
      mismatches += lit.at<cv::Vec3b>(y, x) != sample_bilinear(atlas.rgb, p);
      const cv::Vec3d v = Bilinear(atlas.rgb.size(), p).read_vec3d(atlas.rgb);
      for (int k = 0; k < 3; ++k) ties += v[k] - std::floor(v[k]) == 0.5;
      outside += p.x < 0 || p.y < 0 || p.x > atlas.rgb.cols - 1 || p.y > atlas.rgb.rows - 1;
    }
  }
  EXPECT_EQ(mismatches, 0);
  // The cases the test is for are there (5862 of 21168 channel reads are ties, 2831 of 7056 points
  // lie beyond the image): a change to the normals that lost them would fail here.
  EXPECT_GE(ties, 3 * lit.rows * lit.cols / 5);
  EXPECT_GE(outside, lit.rows * lit.cols / 5);
}

}  // namespace
}  // namespace ss
