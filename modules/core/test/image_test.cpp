#include "ss/core/image.hpp"

#include <gtest/gtest.h>

namespace ss {
namespace {

TEST(Image, LuminanceIsThePapersWeights) {
  cv::Mat rgb(1, 4, CV_8UC3);
  rgb.at<cv::Vec3b>(0, 0) = {255, 0, 0};
  rgb.at<cv::Vec3b>(0, 1) = {0, 255, 0};
  rgb.at<cv::Vec3b>(0, 2) = {0, 0, 255};
  rgb.at<cv::Vec3b>(0, 3) = {10, 20, 30};
  const cv::Mat y = luminance(rgb);
  ASSERT_EQ(y.type(), CV_32FC1);
  EXPECT_NEAR(y.at<float>(0, 0), 0.299f * 255, 1e-4);
  EXPECT_NEAR(y.at<float>(0, 1), 0.587f * 255, 1e-4);
  EXPECT_NEAR(y.at<float>(0, 2), 0.114f * 255, 1e-4);
  EXPECT_NEAR(y.at<float>(0, 3), 0.299f * 10 + 0.587f * 20 + 0.114f * 30, 1e-4);
}

TEST(Image, FloatRoundTrip) {
  cv::Mat rgb(3, 3, CV_8UC3);
  cv::randu(rgb, 0, 256);
  const cv::Mat back = to_rgb8(to_rgb32f(rgb));
  EXPECT_EQ(cv::norm(rgb, back, cv::NORM_INF), 0);
}

TEST(Image, RefusesWrongTypes) {
  EXPECT_THROW(luminance(cv::Mat(2, 2, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(luminance(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(to_rgb32f(cv::Mat(2, 2, CV_32FC3)), std::invalid_argument);
}

}  // namespace
}  // namespace ss
