// Image and channel conventions shared by every module.
//
//  * Colour images are cv::Mat in RGB order (not OpenCV's BGR): CV_8UC3 for 8-bit, CV_32FC3 for
//    float in [0, 1]. The conversion from and to BGR happens only in image_io.
//  * Masks are CV_8UC1, 255 inside and 0 outside.
//  * Luminance is the paper's y = 0.299 r + 0.587 g + 0.114 b, as CV_32FC1 in the units of the
//    input (0..255 for 8-bit input, 0..1 for float input).
//  * Pixel centres are at integer coordinates, x right, y down (OpenCV's convention).
#pragma once

#include <opencv2/core.hpp>

namespace ss {

inline constexpr float kLumaR = 0.299f;
inline constexpr float kLumaG = 0.587f;
inline constexpr float kLumaB = 0.114f;

inline float luminance(const cv::Vec3b& rgb) {
  return kLumaR * rgb[0] + kLumaG * rgb[1] + kLumaB * rgb[2];
}
inline float luminance(const cv::Vec3f& rgb) {
  return kLumaR * rgb[0] + kLumaG * rgb[1] + kLumaB * rgb[2];
}
inline double luminance(const cv::Vec3d& rgb) {
  return kLumaR * rgb[0] + kLumaG * rgb[1] + kLumaB * rgb[2];
}

// Luminance plane of an RGB image (CV_8UC3 or CV_32FC3) as CV_32FC1.
cv::Mat luminance(const cv::Mat& rgb);

// CV_8UC3 RGB <-> CV_32FC3 RGB in [0, 1]; to_rgb8 rounds and saturates.
cv::Mat to_rgb32f(const cv::Mat& rgb8);
cv::Mat to_rgb8(const cv::Mat& rgb32f);

// Throws naming `name` unless `img` is non-empty of the given type.
void check_image(const cv::Mat& img, const char* name, int type);

}  // namespace ss
