// decode_png_fast (codecs.hpp): the PNG files most inputs are (8- or 16-bit grey, grey + alpha, RGB
// or RGBA, not interlaced, no tRNS chunk) read without libpng: the IDAT chunks' CRCs checked, their
// zlib stream inflated whole by libdeflate (two to three times zlib's speed, and a normal map is
// the largest file a render reads), the rows unfiltered and laid out as libpng lays them out for
// decode_png. A PNG's pixels are fixed by its bytes, so any correct decoder gives these; anything
// else, or anything it finds wrong, goes to libpng, which decides.
#include <libdeflate.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "codecs.hpp"

namespace ss::codecs {
namespace {

// A chunk's CRC (over its type and data) as stored after it.
bool crc_holds(const unsigned char* type, std::uint32_t length) {
  return libdeflate_crc32(0, type, std::size_t(length) + 4) == be32(type + 4 + length);
}

struct Decompressor {
  libdeflate_decompressor* d = libdeflate_alloc_decompressor();
  ~Decompressor() { libdeflate_free_decompressor(d); }
};

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// Undoes row's filter in place (PNG's five filters over bytes, `bpp` bytes a pixel); `above` is the
// unfiltered row before (zeros for the first). False for an unknown filter type.
bool unfilter(unsigned char type, unsigned char* row, const unsigned char* above, std::size_t n, std::size_t bpp) {
  switch (type) {
    case 0: return true;
    case 1:
      for (std::size_t i = bpp; i < n; ++i) row[i] = static_cast<unsigned char>(row[i] + row[i - bpp]);
      return true;
    case 2:
      for (std::size_t i = 0; i < n; ++i) row[i] = static_cast<unsigned char>(row[i] + above[i]);
      return true;
    case 3:
      for (std::size_t i = 0; i < bpp; ++i) row[i] = static_cast<unsigned char>(row[i] + (above[i] >> 1));
      for (std::size_t i = bpp; i < n; ++i) row[i] = static_cast<unsigned char>(row[i] + ((row[i - bpp] + above[i]) >> 1));
      return true;
    case 4:
      for (std::size_t i = 0; i < bpp; ++i) row[i] = static_cast<unsigned char>(row[i] + above[i]);  // paeth(0, b, 0) = b
      for (std::size_t i = bpp; i < n; ++i) {
        row[i] = static_cast<unsigned char>(row[i] + paeth(row[i - bpp], above[i], above[i - bpp]));
      }
      return true;
    default: return false;
  }
}

// One unfiltered row (`in`, PNG's samples: big-endian at 16 bits) into OpenCV's layout as libpng
// gives it to decode_png: BGR or BGRA, grey + alpha as BGRA, 16-bit samples little-endian.
template <class T>
void lay_out(const unsigned char* in, unsigned char* out_bytes, int width, int png_channels) {
  const auto sample = [in](int i) {  // sample i of the row, in the machine's order
    T v;
    std::memcpy(&v, in + sizeof(T) * static_cast<std::size_t>(i), sizeof v);
    if constexpr (sizeof(T) == 2) v = static_cast<T>(__builtin_bswap16(v));
    return v;
  };
  T* out = reinterpret_cast<T*>(out_bytes);  // a Mat row: aligned for T
  switch (png_channels) {
    case 1:
      for (int x = 0; x < width; ++x) out[x] = sample(x);
      break;
    case 2:  // grey, alpha -> B G R A
      for (int x = 0; x < width; ++x) {
        const T g = sample(2 * x), a = sample(2 * x + 1);
        out[4 * x] = g, out[4 * x + 1] = g, out[4 * x + 2] = g, out[4 * x + 3] = a;
      }
      break;
    case 3:
      for (int x = 0; x < width; ++x) {
        const T r = sample(3 * x), g = sample(3 * x + 1), b = sample(3 * x + 2);
        out[3 * x] = b, out[3 * x + 1] = g, out[3 * x + 2] = r;
      }
      break;
    default:
      for (int x = 0; x < width; ++x) {
        const T r = sample(4 * x), g = sample(4 * x + 1), b = sample(4 * x + 2), a = sample(4 * x + 3);
        out[4 * x] = b, out[4 * x + 1] = g, out[4 * x + 2] = r, out[4 * x + 3] = a;
      }
  }
}

}  // namespace

bool decode_png_fast(const std::vector<unsigned char>& bytes, cv::Mat& out) {
  static const unsigned char signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const std::size_t size = bytes.size();
  if (size < 8 + 25 || std::memcmp(bytes.data(), signature, 8) != 0) return false;
  const unsigned char* b = bytes.data();
  // IHDR: first, 13 bytes, a kind read here, its CRC right.
  if (be32(b + 8) != 13 || std::memcmp(b + 12, "IHDR", 4) != 0 || !crc_holds(b + 12, 13)) return false;
  const std::uint32_t width = be32(b + 16), height = be32(b + 20);
  const int depth = b[24], colour = b[25];
  if (width == 0 || height == 0 || width > (1u << 30) || height > (1u << 30)) return false;
  if ((depth != 8 && depth != 16) || b[26] != 0 || b[27] != 0 || b[28] != 0) return false;  // deflate, filters 0, not interlaced
  const int png_channels = colour == 0 ? 1 : colour == 4 ? 2 : colour == 2 ? 3 : colour == 6 ? 4 : 0;
  if (png_channels == 0) return false;

  // The chunks up to IEND: the IDATs' data, contiguous and CRC-checked; a tRNS chunk or an unknown
  // critical chunk is libpng's to handle.
  std::vector<unsigned char> joined;
  const unsigned char* single = nullptr;  // the data when there is one IDAT: read in place
  std::size_t idat_bytes = 0, idat_chunks = 0;
  bool idat_ended = false, seen_iend = false;
  for (std::size_t at = 8 + 25; !seen_iend;) {
    if (size - at < 12) return false;
    const std::uint32_t length = be32(b + at);
    const unsigned char* type = b + at + 4;
    if (length > (1u << 31) - 1 || size - at - 12 < length) return false;
    const bool idat = std::memcmp(type, "IDAT", 4) == 0;
    if (idat) {
      if (idat_ended || !crc_holds(type, length)) return false;
      if (idat_chunks == 1) joined.assign(single, single + idat_bytes);
      if (idat_chunks == 0) single = type + 4;
      else joined.insert(joined.end(), type + 4, type + 4 + length);
      idat_bytes += length;
      ++idat_chunks;
    } else {
      idat_ended = idat_chunks > 0;
      if (std::memcmp(type, "IEND", 4) == 0) {
        seen_iend = true;
      } else if (std::memcmp(type, "tRNS", 4) == 0 || std::memcmp(type, "IHDR", 4) == 0) {
        return false;
      } else if (std::memcmp(type, "PLTE", 4) == 0 ? (colour & 2) == 0 : (type[0] & 0x20) == 0) {
        return false;  // a palette in a grey image, or a critical chunk we do not know
      }
    }
    at += 12 + std::size_t(length);
  }
  if (idat_chunks == 0) return false;
  const unsigned char* idat = idat_chunks == 1 ? single : joined.data();
  // zlib's header with a 32 KB window (libpng writes smaller ones only for small images): libdeflate
  // reads any stream with that window, as zlib does; with a smaller one zlib can refuse what it reads.
  if (idat_bytes < 2 || (idat[0] >> 4) != 7) return false;

  const std::size_t bpp = std::size_t(png_channels) * (depth / 8), row_bytes = bpp * width;
  const std::size_t stride = row_bytes + 1;  // the filter byte, then the row
  const std::unique_ptr<unsigned char[]> rows(new unsigned char[stride * height]);  // all written: not zeroed
  unsigned char* const raw = rows.get();
  thread_local Decompressor inflater;
  if (!inflater.d) return false;
  // Exactly the rows' size: a stream that ends short, runs long or fails its Adler-32 is libpng's.
  if (libdeflate_zlib_decompress(inflater.d, idat, idat_bytes, raw, stride * height, nullptr) != LIBDEFLATE_SUCCESS) {
    return false;
  }
  const std::vector<unsigned char> zeros(row_bytes, 0);
  for (std::uint32_t y = 0; y < height; ++y) {
    unsigned char* row = raw + stride * y;
    const unsigned char* above = y == 0 ? zeros.data() : row - stride + 1;
    if (!unfilter(row[0], row + 1, above, row_bytes, bpp)) return false;
  }
  const int channels = png_channels == 1 ? 1 : png_channels == 3 ? 3 : 4;
  out.create(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(depth == 16 ? CV_16U : CV_8U, channels));
  for (std::uint32_t y = 0; y < height; ++y) {
    const unsigned char* row = raw + stride * y + 1;
    if (depth == 8) lay_out<std::uint8_t>(row, out.ptr(static_cast<int>(y)), static_cast<int>(width), png_channels);
    else lay_out<std::uint16_t>(row, out.ptr(static_cast<int>(y)), static_cast<int>(width), png_channels);
  }
  return true;
}

}  // namespace ss::codecs
