// H.264 MP4 files of a frame sequence (analogy_render --video FILE.mp4 --fps 24), through
// OpenCV's VideoWriter with its FFMPEG backend: Debian's OpenCV encodes 'avc1' with libavcodec's
// libx264, in process, so no external program is run.
//
// The file is written atomically: the encoder writes a temporary beside the output (listed for
// the apps' SIGINT/SIGTERM handler, ss::PendingFile), and finish() renames it onto the output once
// every frame is in; an error or an interruption leaves no partial video. H.264 is lossy and 4:2:0
// (colour at half resolution): a frame comes back close to what was written, not equal.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/fields.hpp"

namespace ss::video {

struct VideoOptions {
  double fps = 24;  // frames per second, in (0, 240]

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

inline constexpr std::string_view kVideoGroup = "video";
inline constexpr std::array kVideoFields{
    ss::fields::field<&VideoOptions::fps>({.name = "fps", .group = kVideoGroup, .help = "frames per second of the video",
                                           .expected = "frames per second in (0, 240]",
                                           .range = {.min = 0, .max = 240, .min_open = true}}),
};
inline constexpr std::span<const ss::fields::Field<VideoOptions>> video_fields() { return kVideoFields; }

class VideoWriter {
 public:
  // Refuses (std::invalid_argument naming the path) a path that does not end in .mp4, and
  // (std::runtime_error, as ss::write_file_atomic) one whose folder is missing. Nothing appears
  // under `path` before finish().
  explicit VideoWriter(const std::string& path, const VideoOptions& options = {});
  ~VideoWriter();  // unfinished: the temporary is removed
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends a frame: CV_8UC3 RGB or CV_8UC1 grey, every frame of the first one's size (an RGBA
  // frame is refused: compose it over a background first). H.264's 4:2:0 needs an even width and
  // height; an odd one is padded by repeating the last column or row. Throws std::invalid_argument
  // for a wrong type or size, std::runtime_error when the encoder cannot be opened.
  void write(const cv::Mat& frame);
  // Flushes the encoder, checks that the file holds every frame, and renames it onto the output.
  // Throws std::invalid_argument with no frame written, std::runtime_error naming the path when
  // the file is short or cannot be renamed (the temporary is then removed).
  void finish();
  // Gives the video up: the encoder closes and the temporary is removed (as when the writer is
  // destroyed unfinished). A finished or discarded writer refuses write() and finish().
  void discard();

  int frames() const;
  cv::Size frame_size() const;  // the frames' size as given (empty before the first)
  cv::Size video_size() const;  // the encoded size: frame_size() rounded up to even
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What a video file holds, as OpenCV's FFMPEG backend reads it.
struct VideoInfo {
  int frames = 0;      // frames decoded
  cv::Size size;       // px
  double fps = 0;
  std::string codec;   // the four-character code: "avc1" for H.264 in MP4
};

// Decodes every frame. Throws ss::InputError naming the file when it is missing or not a video
// OpenCV can read.
VideoInfo probe_video(const std::string& path);
// The frames as CV_8UC3 RGB. Throws as probe_video.
std::vector<cv::Mat> read_video(const std::string& path);

}  // namespace ss::video
