#include <filesystem>
#include <optional>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/quiet_stderr.hpp"
#include "ss/video/video.hpp"

namespace ss::video {

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

void VideoOptions::check() const { ss::fields::check(video_fields(), *this); }

struct VideoWriter::Impl {
  VideoOptions options;
  std::string path;
  std::optional<PendingFile> file;  // the temporary the encoder writes
  cv::VideoWriter encoder;
  cv::Size frame_size, video_size;
  int frames = 0;
  cv::Mat bgr, padded;  // reused per frame
};

VideoWriter::VideoWriter(const std::string& path, const VideoOptions& options) : impl_(std::make_unique<Impl>()) {
  options.check();
  if (lower_extension(path) != ".mp4") fail_arg("video", to_display(path), "a file name ending in .mp4 (H.264 in MP4)");
  impl_->options = options;
  impl_->path = path;
  impl_->file.emplace(path, ".mp4");  // the encoder picks the container by the extension
}

VideoWriter::~VideoWriter() = default;  // the encoder closes, then the unfinished temporary goes
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;

int VideoWriter::frames() const { return impl_->frames; }
cv::Size VideoWriter::frame_size() const { return impl_->frame_size; }
cv::Size VideoWriter::video_size() const { return impl_->video_size; }
const std::string& VideoWriter::path() const { return impl_->path; }

void VideoWriter::write(const cv::Mat& frame) {
  Impl& v = *impl_;
  check_arg(v.file && !v.file->committed(), "video", v.path, "a video neither finished nor discarded");
  if (frame.type() != CV_8UC3 && frame.type() != CV_8UC1) {
    fail_arg("video frame " + std::to_string(v.frames), "a " + std::to_string(frame.channels()) + "-channel image of depth " +
                                                            std::to_string(frame.depth()),
             frame.type() == CV_8UC4 ? "8-bit RGB or grey (compose an RGBA frame over a background first)"
                                     : "8-bit RGB (CV_8UC3) or grey (CV_8UC1)");
  }
  if (v.frames == 0) {
    check_arg(!frame.empty(), "video frame 0", "empty", "an image");
    v.frame_size = frame.size();
    v.video_size = cv::Size(frame.cols + frame.cols % 2, frame.rows + frame.rows % 2);
    if (!cv::videoio_registry::hasBackend(cv::CAP_FFMPEG)) {
      throw std::runtime_error("output '" + v.path + "': this OpenCV has no FFMPEG video backend to encode H.264 with");
    }
    {
      const QuietStderrScope quiet;  // libavcodec's and OpenCV's own lines when the encoder cannot open
      v.encoder.open(v.file->temporary(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), v.options.fps,
                     v.video_size, true);
    }
    if (!v.encoder.isOpened()) {
      throw std::runtime_error("output '" + v.path + "': OpenCV's FFMPEG backend cannot open an H.264 (avc1) encoder at " +
                               std::to_string(v.video_size.width) + "x" + std::to_string(v.video_size.height));
    }
  } else if (frame.size() != v.frame_size) {
    fail_arg("video frame " + std::to_string(v.frames),
             std::to_string(frame.cols) + "x" + std::to_string(frame.rows),
             "the first frame's size, " + std::to_string(v.frame_size.width) + "x" + std::to_string(v.frame_size.height));
  }
  // OpenCV's encoders take BGR; ours are RGB.
  cv::cvtColor(frame, v.bgr, frame.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_RGB2BGR);
  if (v.video_size != v.frame_size) {
    cv::copyMakeBorder(v.bgr, v.padded, 0, v.video_size.height - v.frame_size.height, 0,
                       v.video_size.width - v.frame_size.width, cv::BORDER_REPLICATE);
    v.encoder.write(v.padded);
  } else {
    v.encoder.write(v.bgr);
  }
  ++v.frames;
}

void VideoWriter::finish() {
  Impl& v = *impl_;
  check_arg(v.file && !v.file->committed(), "video", v.path, "a video neither finished nor discarded");
  check_arg(v.frames > 0, "video", v.path, "at least one frame before it is finished");
  v.encoder.release();  // flushes the encoder's delayed frames and writes the MP4's index
  // The encoder reports no errors on write: count what the file holds (a full disk, a temporary
  // removed by a signal).
  cv::VideoCapture check;
  {
    const QuietStderrScope quiet;
    check.open(v.file->temporary(), cv::CAP_FFMPEG);
  }
  const int held = check.isOpened() ? static_cast<int>(check.get(cv::CAP_PROP_FRAME_COUNT)) : 0;
  check.release();
  if (held != v.frames) {
    v.file.reset();  // removes the temporary
    throw std::runtime_error("output '" + v.path + "': the encoder wrote " + std::to_string(held) + " of " +
                             std::to_string(v.frames) + " frames");
  }
  v.file->commit();
}

void VideoWriter::discard() {
  impl_->encoder.release();
  impl_->file.reset();
}

}  // namespace ss::video
