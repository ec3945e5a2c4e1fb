// The PNG and JPEG codecs (src/codecs.hpp) against OpenCV's imgcodecs, which they replace: every
// kind of file the project reads decodes to the same Mat (type, size, bytes) as
// cv::imdecode(IMREAD_UNCHANGED), broken files fail in both, and the JPEG encoder writes
// cv::imencode's bytes. The files are written here with libpng and libjpeg, in every colour type,
// bit depth and layout.
#include "../src/codecs.hpp"

#include <gtest/gtest.h>

#include <csetjmp>
#include <cstdio>
#include <string>
#include <vector>

#include <jpeglib.h>
#include <png.h>
#include <zlib.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/rng.hpp"

namespace ss {
namespace {

using Bytes = std::vector<unsigned char>;

// ---- PNG files of every kind ----

struct PngKind {
  std::string name;
  int colour_type, bit_depth;
  bool interlaced = false, transparency = false;  // a tRNS chunk
  int filters = -1;  // png_set_filter's mask (PNG_FILTER_NONE ... PNG_ALL_FILTERS); -1: libpng's choice
};

void png_append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void png_no_flush(png_structp) {}

// A w x h image of kind k with noisy samples (every value of a low bit depth occurs).
Bytes make_png(const PngKind& k, int w, int h, Rng& rng) {
  Bytes out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    ADD_FAILURE() << "libpng failed writing " << k.name;
    png_destroy_write_struct(&png, &info);
    return {};
  }
  png_set_write_fn(png, &out, png_append, png_no_flush);
  png_set_IHDR(png, info, w, h, k.bit_depth, k.colour_type, k.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (k.filters >= 0) png_set_filter(png, PNG_FILTER_TYPE_BASE, k.filters);
  const int levels = 1 << std::min(k.bit_depth, 8);
  std::vector<png_color> palette;
  std::vector<png_byte> alphas;
  if (k.colour_type == PNG_COLOR_TYPE_PALETTE) {
    for (int i = 0; i < levels; ++i) {
      palette.push_back({static_cast<png_byte>(rng.below(256)), static_cast<png_byte>(rng.below(256)),
                         static_cast<png_byte>(rng.below(256))});
      alphas.push_back(static_cast<png_byte>(rng.below(256)));
    }
    png_set_PLTE(png, info, palette.data(), levels);
    if (k.transparency) png_set_tRNS(png, info, alphas.data(), levels / 2, nullptr);
  } else if (k.transparency) {
    png_color_16 key{};
    key.gray = static_cast<png_uint_16>(rng.below(levels));
    key.red = key.gray, key.green = static_cast<png_uint_16>(rng.below(levels)), key.blue = key.gray;
    png_set_tRNS(png, info, nullptr, 0, &key);
  }
  png_write_info(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  std::vector<Bytes> rows(static_cast<std::size_t>(h), Bytes(row_bytes));
  std::vector<png_bytep> pointers;
  for (auto& r : rows) {
    for (auto& b : r) b = static_cast<unsigned char>(rng.below(256));  // any samples, packed or not
    pointers.push_back(r.data());
  }
  png_write_image(png, pointers.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::vector<PngKind> png_kinds() {
  std::vector<PngKind> kinds;
  for (int depth : {1, 2, 4, 8, 16}) kinds.push_back({"grey " + std::to_string(depth), PNG_COLOR_TYPE_GRAY, depth});
  for (int depth : {1, 2, 4, 8}) kinds.push_back({"palette " + std::to_string(depth), PNG_COLOR_TYPE_PALETTE, depth});
  for (int depth : {8, 16}) {
    const std::string d = std::to_string(depth);
    kinds.push_back({"grey+alpha " + d, PNG_COLOR_TYPE_GRAY_ALPHA, depth});
    kinds.push_back({"RGB " + d, PNG_COLOR_TYPE_RGB, depth});
    kinds.push_back({"RGBA " + d, PNG_COLOR_TYPE_RGB_ALPHA, depth});
    kinds.push_back({"RGB tRNS " + d, PNG_COLOR_TYPE_RGB, depth, false, true});
    kinds.push_back({"grey tRNS " + d, PNG_COLOR_TYPE_GRAY, depth, false, true});
  }
  kinds.push_back({"palette tRNS 8", PNG_COLOR_TYPE_PALETTE, 8, false, true});
  kinds.push_back({"palette tRNS 2", PNG_COLOR_TYPE_PALETTE, 2, false, true});
  kinds.push_back({"grey tRNS 4", PNG_COLOR_TYPE_GRAY, 4, false, true});
  const std::size_t plain = kinds.size();
  for (std::size_t i = 0; i < plain; ++i) {
    PngKind k = kinds[i];
    k.name += " interlaced";
    k.interlaced = true;
    kinds.push_back(k);
  }
  return kinds;
}

void expect_same_decode(const Bytes& bytes, const cv::Mat& mine, const std::string& what) {
  const cv::Mat theirs = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mine.empty(), theirs.empty()) << what;
  if (theirs.empty()) return;
  ASSERT_EQ(mine.type(), theirs.type()) << what;
  ASSERT_EQ(mine.size(), theirs.size()) << what;
  cv::Mat diff;
  cv::compare(mine.reshape(1), theirs.reshape(1), diff, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(diff), 0) << what;
}

TEST(Codecs, PngDecodesAsImgcodecsInEveryColourTypeDepthAndLayout) {
  Rng rng(5);
  int decoded = 0;
  for (const PngKind& k : png_kinds()) {
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(37, 29)}) {
      const Bytes bytes = make_png(k, size.width, size.height, rng);
      ASSERT_FALSE(bytes.empty()) << k.name;
      const cv::Mat mine = codecs::decode_png(bytes);
      expect_same_decode(bytes, mine, k.name + " " + std::to_string(size.width) + "x" + std::to_string(size.height));
      decoded += !mine.empty();
    }
  }
  EXPECT_EQ(decoded, static_cast<int>(png_kinds().size()) * 3);  // every one of them decodes
}

// decode_png's own reader (png_fast_decode.cpp) takes 8- and 16-bit grey, grey + alpha, RGB and
// RGBA without tRNS, not interlaced, with a 32 KB zlib window (files over 32 KB of rows: libpng
// writes smaller windows below), under each of PNG's filters and in several IDAT chunks; it gives
// imgcodecs' pixels, and leaves every other kind and every broken file to libpng.
TEST(Codecs, PngFastReaderReadsTheCommonKindsAsImgcodecsAndLeavesTheRest) {
  Rng rng(6);
  int read = 0;
  for (const int colour : {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA}) {
    for (const int depth : {8, 16}) {
      for (const int filters : {PNG_FILTER_NONE, PNG_FILTER_SUB, PNG_FILTER_UP, PNG_FILTER_AVG, PNG_FILTER_PAETH,
                                PNG_ALL_FILTERS}) {
        const PngKind k{"colour " + std::to_string(colour) + " depth " + std::to_string(depth) + " filters " +
                            std::to_string(filters), colour, depth, false, false, filters};
        const Bytes bytes = make_png(k, 190, 181, rng);
        cv::Mat mine;
        EXPECT_TRUE(codecs::decode_png_fast(bytes, mine)) << k.name;
        expect_same_decode(bytes, mine, k.name);
        read += !mine.empty();
      }
    }
  }
  EXPECT_EQ(read, 4 * 2 * 6);
  for (const PngKind& k : png_kinds()) {  // what it leaves: low depths, palettes, tRNS, interlacing
    const bool common = k.bit_depth >= 8 && k.colour_type != PNG_COLOR_TYPE_PALETTE && !k.transparency && !k.interlaced;
    if (common) continue;
    cv::Mat mine;
    EXPECT_FALSE(codecs::decode_png_fast(make_png(k, 190, 181, rng), mine)) << k.name;
  }
  // Broken files: a bad IDAT CRC, damaged data, too few rows, too many.
  const Bytes good = make_png({"RGB 8", PNG_COLOR_TYPE_RGB, 8}, 190, 181, rng);
  Bytes crc = good, damaged = good;
  crc[good.size() - 20] ^= 1;
  for (std::size_t i = good.size() / 2; i < good.size() / 2 + 64; ++i) damaged[i] ^= 0x5a;
  Bytes short_rows = make_png({"RGB 8", PNG_COLOR_TYPE_RGB, 8}, 190, 181, rng), long_rows = short_rows;
  short_rows[20 + 3] = 182;  // IHDR says a row more than the data holds (its CRC redone)
  long_rows[20 + 3] = 180;   // a row fewer
  for (Bytes* b : {&short_rows, &long_rows}) {
    const std::uint32_t c = static_cast<std::uint32_t>(crc32(0, b->data() + 12, 17));
    for (int i = 0; i < 4; ++i) (*b)[29 + i] = static_cast<unsigned char>(c >> (24 - 8 * i));
  }
  for (const auto& [name, bytes] : {std::pair<const char*, const Bytes*>{"bad CRC", &crc}, {"damaged", &damaged},
                                    {"too few rows", &short_rows}, {"too many rows", &long_rows}}) {
    cv::Mat mine;
    EXPECT_FALSE(codecs::decode_png_fast(*bytes, mine)) << name;
    expect_same_decode(*bytes, codecs::decode_png(*bytes), name);  // libpng's verdict, as imgcodecs'
  }
}

// ---- JPEG files ----

struct JpegKind {
  std::string name;
  J_COLOR_SPACE space;
  int components;
  bool progressive = false;
  int subsampling = 2;   // luma sampling factor: 2 = 4:2:0, 1 = 4:4:4
  int restart = 0;       // restart interval in MCU rows
  bool optimise = false;
};

struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
};
void jpeg_fail(j_common_ptr info) { std::longjmp(reinterpret_cast<JpegErrors*>(info->err)->jump, 1); }

Bytes make_jpeg(const JpegKind& k, int w, int h, Rng& rng) {
  jpeg_compress_struct c{};
  JpegErrors errors{};
  c.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpeg_fail;
  unsigned char* data = nullptr;
  unsigned long size = 0;
  std::vector<unsigned char> row(static_cast<std::size_t>(w) * k.components);
  if (setjmp(errors.jump)) {
    ADD_FAILURE() << "libjpeg failed writing " << k.name;
    jpeg_destroy_compress(&c);
    return {};
  }
  jpeg_create_compress(&c);
  jpeg_mem_dest(&c, &data, &size);
  c.image_width = static_cast<JDIMENSION>(w);
  c.image_height = static_cast<JDIMENSION>(h);
  c.input_components = k.components;
  c.in_color_space = k.space;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, 90, TRUE);
  if (k.components == 3) c.comp_info[0].h_samp_factor = c.comp_info[0].v_samp_factor = k.subsampling;
  c.restart_in_rows = k.restart;
  c.optimize_coding = k.optimise ? TRUE : FALSE;
  if (k.progressive) jpeg_simple_progression(&c);
  if (k.space == JCS_CMYK) jpeg_set_colorspace(&c, JCS_YCCK);
  jpeg_start_compress(&c, TRUE);
  for (int y = 0; y < h; ++y) {
    // A smooth gradient with noise: compressible, and with detail in every block.
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < k.components; ++ch)
        row[static_cast<std::size_t>(x * k.components + ch)] =
            static_cast<unsigned char>((x * 5 + y * 3 + ch * 40 + static_cast<int>(rng.below(30))) & 0xff);
    JSAMPROW r = row.data();
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  Bytes out(data, data + size);
  std::free(data);
  return out;
}

// The file without its Huffman tables (DHT segments), as Motion-JPEG frames are stored.
Bytes without_huffman_tables(const Bytes& b) {
  Bytes out(b.begin(), b.begin() + 2);
  std::size_t i = 2;
  while (i + 4 <= b.size() && b[i] == 0xFF && b[i + 1] != 0xDA) {
    const std::size_t len = (std::size_t(b[i + 2]) << 8) | b[i + 3];
    if (b[i + 1] != 0xC4) out.insert(out.end(), b.begin() + i, b.begin() + i + 2 + len);
    i += 2 + len;
  }
  out.insert(out.end(), b.begin() + i, b.end());
  return out;
}

TEST(Codecs, JpegDecodesAsImgcodecsBaselineProgressiveGreyAndCmyk) {
  const std::vector<JpegKind> kinds = {
      {"RGB 4:2:0", JCS_RGB, 3},
      {"RGB 4:4:4", JCS_RGB, 3, false, 1},
      {"RGB progressive", JCS_RGB, 3, true},
      {"RGB optimised, restarts", JCS_RGB, 3, false, 2, 1, true},
      {"grey", JCS_GRAYSCALE, 1},
      {"grey progressive", JCS_GRAYSCALE, 1, true},
      {"CMYK (YCCK)", JCS_CMYK, 4},
  };
  Rng rng(6);
  for (const JpegKind& k : kinds) {
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(17, 9), cv::Size(64, 48)}) {
      const Bytes bytes = make_jpeg(k, size.width, size.height, rng);
      ASSERT_FALSE(bytes.empty()) << k.name;
      const std::string what = k.name + " " + std::to_string(size.width) + "x" + std::to_string(size.height);
      const cv::Mat mine = codecs::decode_jpeg(bytes);
      EXPECT_FALSE(mine.empty()) << what;
      expect_same_decode(bytes, mine, what);
      if (!k.progressive && !k.optimise) {
        const Bytes mjpeg = without_huffman_tables(bytes);  // the standard tables are the default ones
        ASSERT_LT(mjpeg.size(), bytes.size()) << what;
        expect_same_decode(mjpeg, codecs::decode_jpeg(mjpeg), what + " without Huffman tables");
      }
    }
  }
}

TEST(Codecs, BrokenFilesFailInBoth) {
  Rng rng(7);
  const Bytes png = make_png({"RGB 8", PNG_COLOR_TYPE_RGB, 8}, 40, 30, rng);
  const Bytes jpg = make_jpeg({"RGB", JCS_RGB, 3}, 40, 30, rng);
  std::vector<std::pair<std::string, Bytes>> cases = {
      {"empty", {}}, {"PNG signature only", Bytes(png.begin(), png.begin() + 8)},
      {"PNG header only", Bytes(png.begin(), png.begin() + 33)},
      {"PNG half", Bytes(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(png.size() / 2))},
      {"PNG without IEND", Bytes(png.begin(), png.end() - 12)},
      {"JPEG header only", Bytes(jpg.begin(), jpg.begin() + 20)},
  };
  Bytes png_bad = png, png_crc = png, jpg_bad = jpg;
  for (std::size_t i = png.size() / 2; i < png.size() / 2 + 64; ++i) png_bad[i] ^= 0x5a;
  png_crc[png.size() - 20] ^= 1;  // inside IDAT: its CRC fails
  for (std::size_t i = 2; i < 40; ++i) jpg_bad[i] = 0xff;
  cases.push_back({"PNG corrupted", png_bad});
  cases.push_back({"PNG bad CRC", png_crc});
  cases.push_back({"JPEG marker soup", jpg_bad});
  for (const auto& [name, bytes] : cases) {
    const bool is_png = name.rfind("PNG", 0) == 0 || name == "empty";
    const cv::Mat mine = is_png ? codecs::decode_png(bytes) : codecs::decode_jpeg(bytes);
    EXPECT_TRUE(mine.empty()) << name;
    if (!bytes.empty()) {
      EXPECT_TRUE(cv::imdecode(bytes, cv::IMREAD_UNCHANGED).empty()) << name;
    }
  }
  // A JPEG whose entropy data is damaged still decodes (libjpeg warns and goes on): as imgcodecs.
  Bytes jpg_noise = jpg;
  for (std::size_t i = jpg.size() - 60; i < jpg.size() - 40; ++i) jpg_noise[i] = static_cast<unsigned char>(i * 37);
  expect_same_decode(jpg_noise, codecs::decode_jpeg(jpg_noise), "JPEG with damaged entropy data");
}

TEST(Codecs, JpegEncoderWritesImgcodecsBytes) {
  Rng rng(8);
  for (const int channels : {1, 3, 4}) {
    cv::Mat rgb(45, 67, CV_8UC(channels));
    for (int y = 0; y < rgb.rows; ++y)
      for (int x = 0; x < rgb.cols * channels; ++x) rgb.ptr(y)[x] = static_cast<uchar>((x * 3 + y * 7 + rng.below(40)) & 0xff);
    cv::Mat bgr = rgb.clone();
    if (channels == 3) cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    if (channels == 4) cv::cvtColor(rgb, bgr, cv::COLOR_RGBA2BGRA);
    for (int quality : {95, 60}) {
      Bytes theirs;
      ASSERT_TRUE(cv::imencode(".jpg", bgr, theirs, {cv::IMWRITE_JPEG_QUALITY, quality}));
      EXPECT_TRUE(codecs::encode_jpeg(rgb, quality) == theirs) << channels << " channels, quality " << quality;
    }
  }
}

TEST(Codecs, PngEncoderRoundTripsEveryType) {
  Rng rng(9);
  for (const int depth : {CV_8U, CV_16U}) {
    for (const int channels : {1, 3, 4}) {
      cv::Mat rgb(23, 31, CV_MAKETYPE(depth, channels));
      for (int y = 0; y < rgb.rows; ++y) {
        for (int x = 0; x < rgb.cols * channels; ++x) {
          if (depth == CV_8U) rgb.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(rng.below(256));
          if (depth == CV_16U) rgb.ptr<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(rng.below(65536));
        }
      }
      cv::Mat expect = rgb.clone();  // OpenCV's order: BGR(A)
      if (channels == 3) cv::cvtColor(rgb, expect, cv::COLOR_RGB2BGR);
      if (channels == 4) cv::cvtColor(rgb, expect, cv::COLOR_RGBA2BGRA);
      for (const codecs::PngSettings settings : {codecs::kPngFast, codecs::kPngImgcodecs}) {
        const Bytes bytes = codecs::encode_png(rgb, settings);
        const cv::Mat back = codecs::decode_png(bytes);
        ASSERT_EQ(back.type(), expect.type());
        EXPECT_EQ(cv::norm(back, expect, cv::NORM_INF), 0) << depth << " " << channels;
        expect_same_decode(bytes, back, "our PNG");
      }
    }
  }
}

// kPngFast deflates the rows as one stream (png_fast.cpp): large images in 8 and 16 bits read back
// as written through ours and imgcodecs, and the stream finds repeats across the whole image: rows
// of one noise strip repeated cost about one strip.
TEST(Codecs, PngEncoderFindsRepeatsAcrossTheImage) {
  Rng rng(11);
  for (const int depth : {CV_8U, CV_16U}) {
    for (const cv::Size size : {cv::Size(160, 100), cv::Size(700, 520)}) {
      cv::Mat rgb(size, CV_MAKETYPE(depth, 3));
      for (int y = 0; y < rgb.rows; ++y) {
        for (int x = 0; x < rgb.cols * 3; ++x) {
          const int v = (y % 40) < 20 ? static_cast<int>(rng.below(256)) : (x + 3 * y) % 256;  // noise and ramps
          if (depth == CV_8U) rgb.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(v);
          if (depth == CV_16U) rgb.ptr<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(v * 257 + (x & 7));
        }
      }
      cv::Mat expect;
      cv::cvtColor(rgb, expect, cv::COLOR_RGB2BGR);
      const Bytes bytes = codecs::encode_png(rgb, codecs::kPngFast);
      const cv::Mat back = codecs::decode_png(bytes);
      ASSERT_EQ(back.type(), expect.type()) << depth << " " << size;
      EXPECT_EQ(cv::norm(back, expect, cv::NORM_INF), 0) << depth << " " << size;
      expect_same_decode(bytes, back, "our PNG");
    }
  }
  cv::Mat strip(20, 500, CV_8UC3), tall;
  for (int y = 0; y < strip.rows; ++y) {
    for (int x = 0; x < strip.cols * 3; ++x) strip.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(rng.below(256));
  }
  cv::repeat(strip, 30, 1, tall);  // 600 x 500 RGB
  const Bytes bytes = codecs::encode_png(tall, codecs::kPngFast);
  EXPECT_LT(bytes.size(), strip.total() * 3 * 3 / 2) << "the repeats were found";
  EXPECT_EQ(cv::norm(codecs::decode_png(bytes), [&] { cv::Mat b; cv::cvtColor(tall, b, cv::COLOR_RGB2BGR); return b; }(),
                     cv::NORM_INF), 0);
}

// kPngImgcodecs writes imgcodecs' bytes at level 6 (what write_image wrote through it): on noise,
// on smooth ramps (where the adaptive filters pick other filters than None) and on flat runs, in
// every type, at widths that end rows mid-chunk.
TEST(Codecs, PngEncoderWritesImgcodecsBytesAtItsSettings) {
  Rng rng(10);
  for (const int depth : {CV_8U, CV_16U}) {
    for (const int channels : {1, 3, 4}) {
      for (const int kind : {0, 1, 2}) {
        cv::Mat rgb(41, 157, CV_MAKETYPE(depth, channels));
        for (int y = 0; y < rgb.rows; ++y) {
          for (int x = 0; x < rgb.cols * channels; ++x) {
            const int top = depth == CV_8U ? 256 : 65536;
            const int v = kind == 0 ? static_cast<int>(rng.below(static_cast<std::uint64_t>(top))) : kind == 1 ? (x * 37 + y * 11) % top : (x / 40 + y / 9) * 50 % top;
            if (depth == CV_8U) rgb.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(v);
            if (depth == CV_16U) rgb.ptr<std::uint16_t>(y)[x] = static_cast<std::uint16_t>(v);
          }
        }
        cv::Mat bgr = rgb.clone();  // not rgb's own pixels: cvtColor writes in place
        if (channels == 3) cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        if (channels == 4) cv::cvtColor(rgb, bgr, cv::COLOR_RGBA2BGRA);
        Bytes theirs;
        ASSERT_TRUE(cv::imencode(".png", bgr, theirs, {cv::IMWRITE_PNG_COMPRESSION, 6}));
        EXPECT_TRUE(codecs::encode_png(rgb, codecs::kPngImgcodecs) == theirs) << depth << " " << channels << " " << kind;
      }
    }
  }
}

}  // namespace
}  // namespace ss
