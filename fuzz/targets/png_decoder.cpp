// Fuzzes decode_png's own reader (png_fast_decode.cpp) against libpng, which decides every file it
// leaves. Random bytes seldom pass a PNG's CRCs and zlib checks, so the input mostly describes a
// PNG that this target builds with right CRCs and a right zlib stream: the mutations then reach
// the chunk walk, the filters and the layout. Contract: when the fast reader takes a file, libpng
// reads the same pixels of the same type from it. (On the rest decode_png is libpng itself:
// nothing to compare.)
//
// Input: byte 0 the width - 1 (mod 48), byte 1 the height - 1 (mod 48), byte 2 the kind (bits 0-2:
// PNG colour type 0, 2, 4, 6 or an unread one; bit 3: 16-bit; bits 4-5: IDAT chunks 1-4; bit 6: an
// ancillary tEXt chunk between the IDATs; bit 7: the rest is a whole file, used as it is), byte 3
// the deflate level (mod 13), then the rows as PNG stores them (a filter byte, then the samples),
// repeated to fill the image.
#include <libdeflate.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "../../modules/core/src/codecs.hpp"

namespace {

using Bytes = std::vector<unsigned char>;

void put32(Bytes& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (24 - 8 * i)));
}

void chunk(Bytes& out, const char* type, const unsigned char* data, std::size_t n) {
  put32(out, static_cast<std::uint32_t>(n));
  const std::size_t at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + n);
  put32(out, libdeflate_crc32(0, out.data() + at, n + 4));
}

Bytes build(const std::uint8_t* data, std::size_t size) {
  const int width = data[0] % 48 + 1, height = data[1] % 48 + 1, kind = data[2];
  static const int kColours[8] = {0, 2, 4, 6, 0, 2, 3, 1};  // 3: a palette (no PLTE); 1: not a type
  const int colour = kColours[kind & 7], depth = kind & 8 ? 16 : 8, idats = ((kind >> 4) & 3) + 1;
  const int channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 1;
  const std::size_t stride = 1 + static_cast<std::size_t>(width) * channels * (depth / 8);
  Bytes rows(stride * height, 0);
  const std::uint8_t* body = data + 4;
  const std::size_t body_size = size - 4;
  for (std::size_t i = 0; i < rows.size() && body_size > 0; ++i) rows[i] = body[i % body_size];
  libdeflate_compressor* c = libdeflate_alloc_compressor(data[3] % 13);
  if (!c) std::abort();
  Bytes z(libdeflate_zlib_compress_bound(c, rows.size()));
  z.resize(libdeflate_zlib_compress(c, rows.data(), rows.size(), z.data(), z.size()));
  libdeflate_free_compressor(c);
  if (z.empty()) std::abort();

  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  Bytes ihdr;
  put32(ihdr, static_cast<std::uint32_t>(width));
  put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {static_cast<unsigned char>(depth), static_cast<unsigned char>(colour), 0, 0, 0});
  chunk(png, "IHDR", ihdr.data(), ihdr.size());
  const std::size_t part = z.size() / idats;
  for (int i = 0; i < idats; ++i) {
    const std::size_t from = part * i, to = i + 1 == idats ? z.size() : part * (i + 1);
    chunk(png, "IDAT", z.data() + from, to - from);
    if (i == 0 && (kind & 64) && idats > 1) {
      static const unsigned char text[] = "Comment\0between";
      chunk(png, "tEXt", text, sizeof text - 1);
    }
  }
  chunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const Bytes png = data[2] & 128 ? Bytes(data + 4, data + size) : build(data, size);
  cv::Mat fast;
  if (!ss::codecs::decode_png_fast(png, fast)) return 0;
  const cv::Mat libpng = ss::codecs::decode_png_libpng(png);
  if (libpng.empty() || libpng.type() != fast.type() || libpng.size() != fast.size()) std::abort();
  if (cv::norm(libpng, fast, cv::NORM_INF) != 0) std::abort();
  return 0;
}
