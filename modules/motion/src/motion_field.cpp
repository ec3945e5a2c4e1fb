#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "ss/core/check.hpp"
#include "ss/core/image_io.hpp"
#include "ss/motion/motion.hpp"

namespace ss::motion {

namespace {

// Whether every float v of `m` (CV_32F, any channels) has -FLT_MAX <= v < FLT_MAX: finite, and
// refused at FLT_MAX as cv::checkRange's default range does, a row at a time in a loop the
// compiler vectorises.
bool all_finite(const cv::Mat& m) {
  const int count = m.cols * m.channels();
  constexpr float most = std::numeric_limits<float>::max();
  bool good = true;
  for (int y = 0; y < m.rows; ++y) {
    const auto* row = m.ptr<float>(y);
    int row_bad = 0;
    for (int i = 0; i < count; ++i) row_bad |= static_cast<int>(!(row[i] >= -most)) | static_cast<int>(!(row[i] < most));
    good = good && row_bad == 0;
  }
  return good;
}

}  // namespace

void MotionField::check() const {
  check_arg(!motion.empty() && motion.type() == CV_32FC2, "motion", motion.empty() ? "empty" : "of another type",
            "a CV_32FC2 field");
  check_arg(!disocclusion.empty() && disocclusion.type() == CV_8UC1, "disocclusion",
            disocclusion.empty() ? "empty" : "of another type", "a CV_8UC1 mask");
  check_arg(disocclusion.size() == motion.size(), "disocclusion", "of another size", "the motion's size");
  check_arg(all_finite(motion), "motion", "not finite", "finite px");
}

MotionField still_field(cv::Size size) {
  check_arg(size.width >= 1 && size.height >= 1, "size", std::to_string(size.width) + "x" + std::to_string(size.height),
            "at least 1x1");
  return {cv::Mat(size, CV_32FC2, cv::Scalar::all(0)), cv::Mat(size, CV_8UC1, cv::Scalar(0))};
}

namespace {

bool has_exr_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr";
}

}  // namespace

void write_motion(const std::string& path, const MotionField& field) {
  field.check();
  if (!has_exr_extension(path)) throw std::invalid_argument("motion output '" + path + "': expected a .exr path");
  cv::Mat rgb(field.size(), CV_32FC3);
  for (int y = 0; y < rgb.rows; ++y) {
    const auto* m = field.motion.ptr<cv::Vec2f>(y);
    const auto* d = field.disocclusion.ptr<std::uint8_t>(y);
    auto* out = rgb.ptr<cv::Vec3f>(y);
    for (int x = 0; x < rgb.cols; ++x) out[x] = {m[x][0], m[x][1], d[x] ? 1.f : 0.f};
  }
  write_image(path, rgb);
}

MotionField read_motion(const std::string& path) {
  if (!has_exr_extension(path)) fail_input("motion", path, "expected an EXR file (.exr)");
  const cv::Mat rgb = load_rgb32f(path);  // refuses missing, truncated and oversized files
  MotionField field{cv::Mat(rgb.size(), CV_32FC2), cv::Mat(rgb.size(), CV_8UC1)};
  for (int y = 0; y < rgb.rows; ++y) {
    const auto* in = rgb.ptr<cv::Vec3f>(y);
    auto* m = field.motion.ptr<cv::Vec2f>(y);
    auto* d = field.disocclusion.ptr<std::uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      const cv::Vec3f v = in[x];
      const std::string at = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
      if (!std::isfinite(v[0]) || !std::isfinite(v[1])) fail_input("motion", path, at + " has a non-finite motion");
      if (v[2] != 0.f && v[2] != 1.f) fail_input("motion", path, at + " has a disocclusion value other than 0 or 1");
      m[x] = {v[0], v[1]};
      d[x] = v[2] != 0.f ? 255 : 0;
    }
  }
  return field;
}

}  // namespace ss::motion
