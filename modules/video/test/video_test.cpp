#include "ss/video/video.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss_testing/fields_contract.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::video {
namespace {

// Frame i of a small turntable-like clip: a pencil-grey disc hatched with strokes, on warm paper,
// moving right 1.5 px and turning its strokes a little every frame.
cv::Mat clip_frame(cv::Size size, int i) {
  cv::Mat rgb(size, CV_8UC3, cv::Scalar(236, 230, 218));
  const cv::Point2d centre(size.width * 0.4 + 1.5 * i, size.height * 0.5);
  const double radius = size.height * 0.35;
  cv::circle(rgb, centre, int(radius), cv::Scalar(180, 176, 170), cv::FILLED, cv::LINE_AA);
  for (int k = -8; k <= 8; ++k) {
    const double a = 0.6 + 0.03 * i, off = k * radius / 8;
    const cv::Point2d d(std::cos(a), std::sin(a)), n(-d.y, d.x);
    const double half = std::sqrt(std::max(0.0, radius * radius - off * off));
    cv::line(rgb, centre + off * n - half * d, centre + off * n + half * d, cv::Scalar(70, 66, 60), 1, cv::LINE_AA);
  }
  return rgb;
}

TEST(Video, WritesAnH264Mp4ThatReadsBackCloseToItsFrames) {
  testing::TempDir dir;
  const cv::Size size(96, 64);
  const int n = 12;
  const std::string out = dir.file("clip.mp4");
  {
    VideoWriter video(out, {.fps = 24});
    for (int i = 0; i < n; ++i) {
      video.write(clip_frame(size, i));
      EXPECT_FALSE(std::filesystem::exists(out));  // complete or absent
    }
    EXPECT_EQ(video.frames(), n);
    EXPECT_EQ(video.video_size(), size);
    video.finish();
  }
  EXPECT_EQ(testing::count_temporaries(dir.path()), 0);
  const VideoInfo info = probe_video(out);
  EXPECT_EQ(info.frames, n);
  EXPECT_EQ(info.size, size);
  EXPECT_EQ(info.codec, "avc1");
  EXPECT_NEAR(info.fps, 24, 1e-6);
  const std::vector<cv::Mat> back = read_video(out);
  ASSERT_EQ(back.size(), std::size_t(n));
  // Lossy and 4:2:0 at the rate OpenCV sets (about a bit a pixel a frame), but close: each frame
  // here reaches 31.5 dB or more (these 1 px strokes are the hard case); a frame out of order or
  // with red and blue swapped falls far below.
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(back[i].type(), CV_8UC3);
    const double psnr = cv::PSNR(back[i], clip_frame(size, i));
    EXPECT_GT(psnr, 30.0) << "frame " << i;
    if (i > 0) {
      EXPECT_LT(cv::PSNR(back[i], clip_frame(size, i - 1)), psnr - 3) << "frame " << i;
    }
    cv::Mat swapped;
    cv::cvtColor(clip_frame(size, i), swapped, cv::COLOR_RGB2BGR);
    EXPECT_LT(cv::PSNR(back[i], swapped), psnr - 3) << "frame " << i;
  }
  // The bytes are not compared with a second encoding of the same frames: libx264's frame threads
  // do not always give the same bytes on a loaded machine (modules/video/README.md).
}

TEST(Video, OddSizesArePaddedByTheirLastColumnAndRow) {
  testing::TempDir dir;
  const cv::Size size(61, 45);
  VideoWriter video(dir.file("odd.mp4"));
  cv::Mat grey;
  cv::cvtColor(clip_frame(size, 0), grey, cv::COLOR_RGB2GRAY);
  video.write(grey);
  video.write(grey);
  EXPECT_EQ(video.frame_size(), size);
  EXPECT_EQ(video.video_size(), cv::Size(62, 46));
  video.finish();
  const std::vector<cv::Mat> back = read_video(dir.file("odd.mp4"));
  ASSERT_EQ(back.size(), 2u);
  ASSERT_EQ(back[0].size(), cv::Size(62, 46));
  cv::Mat want_grey, want;
  cv::copyMakeBorder(grey, want_grey, 0, 1, 0, 1, cv::BORDER_REPLICATE);
  cv::cvtColor(want_grey, want, cv::COLOR_GRAY2RGB);
  EXPECT_GT(cv::PSNR(back[1], want), 30.0);  // 34 dB here
}

TEST(Video, RefusalsWriteNothing) {
  testing::TempDir dir;
  try {
    VideoWriter bad(dir.file("clip.avi"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "video = '" + dir.file("clip.avi") + "': expected a file name ending in .mp4 (H.264 in MP4)");
  }
  EXPECT_THROW(VideoWriter(dir.file("nope/clip.mp4")), std::runtime_error);
  try {
    VideoWriter fast(dir.file("clip.mp4"), {.fps = 0});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "fps = 0: expected frames per second in (0, 240]");
  }
  {
    VideoWriter video(dir.file("clip.mp4"));
    EXPECT_THROW(video.finish(), std::invalid_argument);  // no frames
    EXPECT_THROW(video.write(cv::Mat(8, 8, CV_8UC4, cv::Scalar::all(9))), std::invalid_argument);
    EXPECT_THROW(video.write(cv::Mat(8, 8, CV_32FC3, cv::Scalar::all(0.5))), std::invalid_argument);
    video.write(clip_frame({32, 24}, 0));
    try {
      video.write(clip_frame({24, 32}, 1));
      ADD_FAILURE();
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "video frame 1 = 24x32: expected the first frame's size, 32x24");
    }
  }  // given up on: no video, no temporary
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  EXPECT_THROW(probe_video(dir.file("clip.mp4")), InputError);
  const std::string not_video = dir.write("text.mp4", "this is not a video");
  EXPECT_THROW(probe_video(not_video), InputError);
}

TEST(Video, AnInterruptedVideoLeavesNoFile) {
  // The apps' SIGINT handler removes the pending temporaries; the run then stops, and finishing
  // (or giving up) must not leave a partial video under the output's name.
  testing::TempDir dir;
  VideoWriter video(dir.file("clip.mp4"));
  for (int i = 0; i < 4; ++i) video.write(clip_frame({48, 32}, i));
  remove_pending_temporaries_from_signal_handler();
  EXPECT_THROW(video.finish(), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Video, FpsIsARegistryField) {
  testing::expect_registry_covers_struct(video_fields());
  testing::expect_check_follows_ranges<VideoOptions>(video_fields(), [](const VideoOptions& o) { o.check(); });
  EXPECT_EQ(VideoOptions{}.fps, 24);
}

}  // namespace
}  // namespace ss::video
