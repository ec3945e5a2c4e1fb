#include "dump.hpp"

#include <filesystem>

#include "ss/core/core.hpp"

namespace ss::apps {

cv::Mat encode_source(const cv::Mat& source) {
  cv::Mat out(source.size(), CV_16UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < source.rows; ++y)
    for (int x = 0; x < source.cols; ++x) {
      const cv::Vec2i s = source.at<cv::Vec2i>(y, x);
      if (s[0] >= 0) out.at<cv::Vec3w>(y, x) = {static_cast<ushort>(s[0]), static_cast<ushort>(s[1]), 65535};
    }
  return out;
}

std::vector<std::string> write_dump(const std::string& folder, const GBuffer& gb, const synth::Result& res) {
  namespace fs = std::filesystem;
  fs::create_directories(folder);
  const cv::Mat images[] = {ss::encode_normals(gb, CV_16U), gb.mask, res.initial, encode_source(res.source)};
  std::vector<std::string> files;
  for (std::size_t i = 0; i < std::size(kDumpFiles); ++i) {
    files.push_back((fs::path(folder) / kDumpFiles[i]).string());
    ss::write_image(files.back(), images[i]);
  }
  return files;
}

}  // namespace ss::apps
