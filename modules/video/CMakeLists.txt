# H.264 MP4 files of frame sequences through OpenCV's videoio (its FFMPEG backend). Core only, so
# that the apps and the Python bindings can write videos without the renderer or the synthesis.
ss_add_module(NAME video
  SOURCES src/video_reader.cpp src/video_writer.cpp
  DEPS ss::core opencv_videoio opencv_imgproc)

# The encoder is libavcodec's libx264 (assembly and threads of its own): its tests run in the
# Release stage only.
ss_add_test(video
  SOURCES test/video_test.cpp
  DEPS ss::video
  LABELS no_sanitizer)
