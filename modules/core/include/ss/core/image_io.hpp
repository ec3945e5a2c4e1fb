// Image files in and out. Loading reads the header first and refuses what it cannot use with one
// clear message (InputError naming the file): missing, empty, truncated or undecodable files,
// unsupported formats, zero or absurd dimensions (over kMaxImagePixels, refused before decoding).
//
// Conversions, so that callers always get RGB:
//  * grayscale is replicated to RGB;
//  * an alpha channel is split off (returned through `alpha` when asked for, else dropped);
//  * 16-bit is scaled to 8-bit by load_rgb8 (v * 255 / 65535, rounded), kept as [0, 1] by load_rgb32f;
//  * EXR (float) is only meaningful for load_rgb32f; load_rgb8 refuses it.
//  * CMYK JPEGs are converted to RGB by the JPEG decoder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ss {

inline constexpr std::int64_t kMaxImagePixels = 100'000'000;  // 100 megapixels

enum class ImageFormat { Png, Jpeg, Bmp, Exr };

struct ImageInfo {
  ImageFormat format;
  int width = 0;
  int height = 0;
  int channels = 0;   // as stored: 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA or CMYK
  int bit_depth = 8;  // 8, 16 or 32 (float)
};

// Decoders' own messages (libpng, OpenCV) are silenced while an image decodes: file descriptor 2
// points at /dev/null meanwhile. A signal handler that prints writes to this descriptor instead
// (async-signal-safe): the real stderr at any moment.
int stderr_fd_for_signal_handler();

// Reads only the header of an encoded image in memory. Throws InputError naming `path`.
ImageInfo probe_image(const std::vector<unsigned char>& bytes, const std::string& path);

// The size an image file declares in its header (read from its first 64 KB), without decoding it;
// nothing when that cannot be read there (the load then names what is wrong).
std::optional<cv::Size> image_size(const std::string& path);

// 8-bit RGB (CV_8UC3). `alpha`, when given, receives CV_8UC1 alpha or an empty Mat.
cv::Mat load_rgb8(const std::string& path, cv::Mat* alpha = nullptr);

// Float RGB in [0, 1] for 8/16-bit files, as stored for EXR (CV_32FC3).
cv::Mat load_rgb32f(const std::string& path, cv::Mat* alpha = nullptr);

// 8-bit single channel (a mask): gray as is, colour by luminance, 16-bit scaled.
cv::Mat load_gray8(const std::string& path);

// Writes an RGB (CV_8UC3, CV_16UC3), RGBA (CV_8UC4), gray (CV_8UC1, CV_16UC1) image, or float
// RGB (CV_32FC3) as EXR, atomically. The format follows the extension (.png, .jpg, .bmp, .exr).
void write_image(const std::string& path, const cv::Mat& img);

}  // namespace ss
