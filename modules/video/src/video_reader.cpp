#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "ss/core/check.hpp"
#include "ss/core/quiet_stderr.hpp"
#include "ss/video/video.hpp"

namespace ss::video {

namespace {

cv::VideoCapture open(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    fail_input("video", path, std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  }
  cv::VideoCapture capture;
  {
    const QuietStderrScope quiet;  // libavformat's own complaint about a file it cannot read
    capture.open(path, cv::CAP_FFMPEG);
  }
  if (!capture.isOpened()) fail_input("video", path, "OpenCV's FFMPEG backend cannot read it as a video");
  return capture;
}

// Decodes every frame, handing each (BGR, OpenCV's) to `take`.
template <class Take>
VideoInfo decode(const std::string& path, Take&& take) {
  cv::VideoCapture capture = open(path);
  VideoInfo info;
  info.fps = capture.get(cv::CAP_PROP_FPS);
  const auto fourcc = static_cast<unsigned>(capture.get(cv::CAP_PROP_FOURCC));
  for (int i = 0; i < 4; ++i) info.codec.push_back(static_cast<char>((fourcc >> (8 * i)) & 0xff));
  cv::Mat frame;
  while (capture.read(frame)) {
    if (info.frames == 0) info.size = frame.size();
    ++info.frames;
    take(frame);
  }
  if (info.frames == 0) fail_input("video", path, "holds no frame OpenCV can decode");
  return info;
}

}  // namespace

VideoInfo probe_video(const std::string& path) {
  return decode(path, [](const cv::Mat&) {});
}

std::vector<cv::Mat> read_video(const std::string& path) {
  std::vector<cv::Mat> frames;
  decode(path, [&](const cv::Mat& bgr) {
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    frames.push_back(rgb);
  });
  return frames;
}

}  // namespace ss::video
