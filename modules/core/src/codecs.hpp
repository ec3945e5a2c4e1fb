// The image codecs behind image_io.cpp (internal to ss_core).
//
// PNG and JPEG are read and written through libpng and libjpeg(-turbo) directly, the libraries
// OpenCV's imgcodecs uses: a decoder gives exactly what cv::imdecode(bytes, IMREAD_UNCHANGED) gives
// (OpenCV's channel order, BGR or BGRA; the same libpng and libjpeg calls), which
// test/codecs_test.cpp checks against imgcodecs itself. EXR and BMP go through imgcodecs, loaded
// at their first use (opencv_codecs.cpp): linking it would load about 140 more shared libraries
// (GDAL's among them) at the start of every program, which took longer than most renders.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ss::codecs {

// A big-endian 32-bit field, as PNG stores its lengths, sizes and CRCs.
inline std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

// Decoders: an empty Mat when the data cannot be decoded (as cv::imdecode). They print nothing.
cv::Mat decode_png(const std::vector<unsigned char>& bytes);
cv::Mat decode_jpeg(const std::vector<unsigned char>& bytes);
// decode_png's own reader of the common files (8- or 16-bit grey, grey + alpha, RGB, RGBA, not
// interlaced, no tRNS): true and `out` set when it read the file, false for anything else or
// anything wrong in it (decode_png then asks libpng). png_fast_decode.cpp.
bool decode_png_fast(const std::vector<unsigned char>& bytes, cv::Mat& out);
// decode_png's libpng path alone (the fuzz target png_decoder holds the two readers to each other).
cv::Mat decode_png_libpng(const std::vector<unsigned char>& bytes);

// Encoders of images in our RGB order (CV_8UC1/3/4, CV_16UC1/3/4 for PNG; CV_8UC1/3/4 for JPEG,
// whose alpha is dropped). Throw std::runtime_error when the library fails.
//
// PNG, in one of two ways:
//  * kPngFast (what write_image writes): libdeflate's level 1, 8-bit images unfiltered, 16-bit ones
//    with the Up filter. Synthesised images are copies of the drawing's pixels, whose repeats
//    deflate finds only unfiltered (smaller and faster than libpng's adaptive filters); 16-bit maps
//    (normals, sources) are smooth and shrink most with Up. Written by png_fast.cpp, as one zlib
//    stream.
//  * kPngImgcodecs: what cv::imencode(".png", bgr, {IMWRITE_PNG_COMPRESSION, 6}) writes, byte for
//    byte (level 6, zlib's default strategy, libpng's adaptive filters).
// The same pixels either way; the sizes and times behind the choice: the core README.
struct PngSettings {
  int level;       // the compression level: libdeflate's for kPngFast, zlib's for kPngImgcodecs
  bool imgcodecs;  // OpenCV's settings (adaptive filters, zlib's default strategy)
};
inline constexpr PngSettings kPngFast{1, false}, kPngImgcodecs{6, true};
std::vector<unsigned char> encode_png(const cv::Mat& rgb, PngSettings settings = kPngFast);
std::vector<unsigned char> encode_png_fast(const cv::Mat& rgb, int level);  // kPngFast's writer, at `level`
// JPEG as OpenCV's encoder writes it (jpeg_set_defaults, baseline tables at `quality`, no
// optimised coding): the same bytes as cv::imencode(".jpg", bgr, {IMWRITE_JPEG_QUALITY, quality}).
std::vector<unsigned char> encode_jpeg(const cv::Mat& rgb, int quality);

// OpenCV's imgcodecs, loaded on first use. decode: as cv::imdecode(bytes, IMREAD_UNCHANGED) (may
// throw cv::Exception); encode: as cv::imencode(ext, bgr, bytes, params). Both throw
// std::runtime_error when the library cannot be loaded.
cv::Mat opencv_decode(const std::vector<unsigned char>& bytes);
bool opencv_encode(const std::string& ext, const cv::Mat& bgr, std::vector<unsigned char>& bytes,
                   const std::vector<int>& params);

}  // namespace ss::codecs
