// kPngFast's writer (codecs.hpp): the PNG container written here and its rows deflated by zlib in
// parts on threads of their own. Each part but the last ends on a byte boundary (Z_SYNC_FLUSH) and
// the next starts with the previous part's last 32 KB as its dictionary, so the parts join into one
// deflate stream that finds the matches one stream would, within a few hundred bytes of its size.
// The number of parts follows from the image's size alone, so the bytes do not depend on the
// machine; the image as libpng reads it is the same whichever writer made it.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <future>
#include <stdexcept>
#include <vector>

#include "codecs.hpp"

namespace ss::codecs {
namespace {

constexpr std::size_t kWindow = 32768;              // deflate's window: the dictionary a part is primed with
// Parts by the raw size: 1 below 256 KB, 2 below 2 MB (an 800 px RGB image), 4 above; a power of
// two, so that on two cores no part waits for a round alone.
std::size_t part_count(std::size_t raw) { return raw < (256u << 10) ? 1 : raw < (2u << 20) ? 2 : 4; }

void put32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

void put_chunk(std::vector<unsigned char>& out, const char* kind, const unsigned char* data, std::size_t n) {
  put32(out, static_cast<std::uint32_t>(n));
  const std::size_t at = out.size();
  out.insert(out.end(), kind, kind + 4);
  if (n) out.insert(out.end(), data, data + n);
  put32(out, static_cast<std::uint32_t>(crc32(0, out.data() + at, static_cast<uInt>(n + 4))));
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

// Raw deflate of data[begin, end) primed with the window before `begin`; the stream ends (final
// block) when `last`, else is flushed to a byte boundary.
std::vector<unsigned char> deflate_part(const std::vector<unsigned char>& data, std::size_t begin, std::size_t end,
                                        int level, bool last) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("zlib could not start a deflate stream");
  }
  const std::size_t primed = std::min(begin, kWindow);
  if (primed) deflateSetDictionary(&z, data.data() + begin - primed, static_cast<uInt>(primed));
  std::vector<unsigned char> out(deflateBound(&z, static_cast<uLong>(end - begin)) + 64);
  z.next_in = const_cast<unsigned char*>(data.data() + begin);
  z.avail_in = static_cast<uInt>(end - begin);
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  const int result = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const bool done = last ? result == Z_STREAM_END : result == Z_OK && z.avail_in == 0;
  // Shrunk by erasing, never by resize(): GCC's -O2 with the sanitizers cannot see that the new
  // size is the smaller and warns of a huge memset on resize's growing path.
  out.erase(out.begin() + (z.next_out - out.data()), out.end());
  deflateEnd(&z);
  if (!done) throw std::runtime_error("zlib could not deflate the image");
  return out;
}

}  // namespace

std::vector<unsigned char> encode_png_fast(const cv::Mat& img, int level) {
  CV_Assert((img.depth() == CV_8U || img.depth() == CV_16U) && img.channels() != 2 && img.channels() <= 4);
  const std::vector<unsigned char> raw = filtered_rows(img);
  // The parts, split at row starts; all but the first on threads of their own.
  const std::size_t row = img.cols * img.elemSize() + 1;
  const std::size_t parts = part_count(raw.size());
  std::vector<std::size_t> cuts;
  for (std::size_t p = 0; p <= parts; ++p) cuts.push_back(static_cast<std::size_t>(img.rows) * p / parts * row);
  std::vector<std::future<std::vector<unsigned char>>> later;
  for (std::size_t p = 1; p < parts; ++p) {
    later.push_back(std::async(std::launch::async, deflate_part, std::cref(raw), cuts[p], cuts[p + 1], level,
                               p + 1 == parts));
  }
  const std::vector<unsigned char> first = deflate_part(raw, cuts[0], cuts[1], level, parts == 1);

  // zlib's header (deflate, 32 KB window, the level's class) and trailer (Adler-32 of the rows).
  const int level_class = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
  std::uint32_t header = (0x78u << 8) | static_cast<std::uint32_t>(level_class << 6);
  header += 31 - header % 31;
  std::vector<unsigned char> idat = {static_cast<unsigned char>(header >> 8), static_cast<unsigned char>(header)};
  idat.insert(idat.end(), first.begin(), first.end());
  for (auto& part : later) {
    const std::vector<unsigned char> bytes = part.get();
    idat.insert(idat.end(), bytes.begin(), bytes.end());
  }
  put32(idat, static_cast<std::uint32_t>(adler32(adler32(0, nullptr, 0), raw.data(), static_cast<uInt>(raw.size()))));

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
