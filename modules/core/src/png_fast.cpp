// kPngFast's writer (codecs.hpp): the PNG container written here and its rows deflated by
// libdeflate as one zlib stream. libdeflate compresses a whole buffer at once, three times zlib's
// speed at its level 1 for a smaller file than zlib's level 2 (the core README has the figures);
// its output depends on the image and the level alone, so the bytes do not depend on the machine.
#include <libdeflate.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "codecs.hpp"

namespace ss::codecs {
namespace {

void put32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

void put_chunk(std::vector<unsigned char>& out, const char* kind, const unsigned char* data, std::size_t n) {
  put32(out, static_cast<std::uint32_t>(n));
  const std::size_t at = out.size();
  out.insert(out.end(), kind, kind + 4);
  if (n) out.insert(out.end(), data, data + n);
  put32(out, libdeflate_crc32(0, out.data() + at, n + 4));
}

// The scanlines as PNG filters them: a filter byte, then the row's samples (16-bit ones big-endian);
// None for 8-bit rows, Up for 16-bit ones (codecs.hpp).
std::vector<unsigned char> filtered_rows(const cv::Mat& img) {
  const std::size_t row = img.cols * img.elemSize();
  std::vector<unsigned char> raw((row + 1) * static_cast<std::size_t>(img.rows));
  const bool wide = img.depth() == CV_16U;
  std::vector<unsigned char> previous(row, 0), current(row);
  for (int y = 0; y < img.rows; ++y) {
    unsigned char* out = raw.data() + (row + 1) * static_cast<std::size_t>(y);
    if (!wide) {
      out[0] = 0;
      std::memcpy(out + 1, img.ptr(y), row);
      continue;
    }
    const auto* in = img.ptr<std::uint16_t>(y);
    for (std::size_t i = 0; i < row / 2; ++i) {
      current[2 * i] = static_cast<unsigned char>(in[i] >> 8);
      current[2 * i + 1] = static_cast<unsigned char>(in[i] & 0xFF);
    }
    out[0] = 2;  // Up
    for (std::size_t i = 0; i < row; ++i) out[1 + i] = static_cast<unsigned char>(current[i] - previous[i]);
    std::swap(previous, current);
  }
  return raw;
}

// The rows as one zlib stream at libdeflate's `level`.
std::vector<unsigned char> zlib_stream(const std::vector<unsigned char>& raw, int level) {
  const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> c(libdeflate_alloc_compressor(level),
                                                                                   libdeflate_free_compressor);
  if (!c) throw std::runtime_error("libdeflate could not start a compressor at level " + std::to_string(level));
  std::vector<unsigned char> out(libdeflate_zlib_compress_bound(c.get(), raw.size()));
  const std::size_t n = libdeflate_zlib_compress(c.get(), raw.data(), raw.size(), out.data(), out.size());
  if (n == 0) throw std::runtime_error("libdeflate could not deflate the image");
  // Shrunk by erasing, never by resize(): GCC's -O2 with the sanitizers cannot see that the new
  // size is the smaller and warns of a huge memset on resize's growing path.
  out.erase(out.begin() + static_cast<std::ptrdiff_t>(n), out.end());
  return out;
}

}  // namespace

std::vector<unsigned char> encode_png_fast(const cv::Mat& img, int level) {
  CV_Assert((img.depth() == CV_8U || img.depth() == CV_16U) && img.channels() != 2 && img.channels() <= 4);
  const std::vector<unsigned char> idat = zlib_stream(filtered_rows(img), level);
  std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  out.reserve(idat.size() + 64);
  std::vector<unsigned char> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(img.cols));
  put32(ihdr, static_cast<std::uint32_t>(img.rows));
  const unsigned char colour_type = img.channels() == 1 ? 0 : img.channels() == 3 ? 2 : 6;
  for (const unsigned char b : {static_cast<unsigned char>(img.depth() == CV_16U ? 16 : 8), colour_type,
                                static_cast<unsigned char>(0), static_cast<unsigned char>(0), static_cast<unsigned char>(0)}) {
    ihdr.push_back(b);
  }
  put_chunk(out, "IHDR", ihdr.data(), ihdr.size());
  put_chunk(out, "IDAT", idat.data(), idat.size());
  put_chunk(out, "IEND", nullptr, 0);
  return out;
}

}  // namespace ss::codecs
