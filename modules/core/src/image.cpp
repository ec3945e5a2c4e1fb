#include "ss/core/image.hpp"

#include "ss/core/check.hpp"

namespace ss {

namespace {
const char* type_name(int type) {
  switch (type) {
    case CV_8UC1: return "CV_8UC1";
    case CV_8UC3: return "CV_8UC3 (RGB)";
    case CV_16UC3: return "CV_16UC3";
    case CV_32FC1: return "CV_32FC1";
    case CV_32FC3: return "CV_32FC3";
    case CV_32SC2: return "CV_32SC2";
    default: return "another type";
  }
}
}  // namespace

void check_image(const cv::Mat& img, const char* name, int type) {
  if (img.empty()) fail_arg(name, "an empty image", std::string("a non-empty ") + type_name(type));
  if (img.type() != type) fail_arg(name, type_name(img.type()), type_name(type));
}

cv::Mat luminance(const cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3 && rgb.type() != CV_32FC3) {
    fail_arg("rgb", rgb.empty() ? "an empty image" : "a non-RGB image", "CV_8UC3 or CV_32FC3");
  }
  cv::Mat y(rgb.size(), CV_32FC1);
  for (int r = 0; r < rgb.rows; ++r) {
    float* out = y.ptr<float>(r);
    if (rgb.depth() == CV_8U) {
      const auto* in = rgb.ptr<cv::Vec3b>(r);
      for (int c = 0; c < rgb.cols; ++c) out[c] = luminance(in[c]);
    } else {
      const auto* in = rgb.ptr<cv::Vec3f>(r);
      for (int c = 0; c < rgb.cols; ++c) out[c] = luminance(in[c]);
    }
  }
  return y;
}

cv::Mat to_rgb32f(const cv::Mat& rgb8) {
  check_image(rgb8, "rgb8", CV_8UC3);
  cv::Mat f;
  rgb8.convertTo(f, CV_32FC3, 1.0 / 255.0);
  return f;
}

cv::Mat to_rgb8(const cv::Mat& rgb32f) {
  check_image(rgb32f, "rgb32f", CV_32FC3);
  cv::Mat b;
  rgb32f.convertTo(b, CV_8UC3, 255.0);
  return b;
}

}  // namespace ss
