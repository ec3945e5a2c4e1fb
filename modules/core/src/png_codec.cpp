// PNG through libpng: the decoder makes the calls OpenCV's PngDecoder makes for IMREAD_UNCHANGED
// (so that the same libpng gives the same pixels), the encoder writes our RGB order with the
// settings in codecs.hpp.
#include <png.h>
#include <zlib.h>  // Z_DEFAULT_STRATEGY

#include <csetjmp>
#include <cstring>
#include <stdexcept>

#include "codecs.hpp"

namespace ss::codecs {
namespace {

// libpng reports errors by longjmp to the setjmp in the function that called it; nothing is printed.
void on_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void on_warning(png_structp, png_const_charp) {}

struct Input {
  const unsigned char* data;
  std::size_t size, at;
};

void read_input(png_structp png, png_bytep out, png_size_t n) {
  auto* in = static_cast<Input*>(png_get_io_ptr(png));
  if (in->size - in->at < n) png_error(png, "PNG input buffer is incomplete");
  std::memcpy(out, in->data + in->at, n);
  in->at += n;
}

struct Reader {
  png_structp png = nullptr;
  png_infop info = nullptr, end = nullptr;
  Input input{};
  ~Reader() { png_destroy_read_struct(&png, &info, &end); }
};

// The image's type as OpenCV 4.6 gives it: colour (and palette) as 3 channels, 4 with a tRNS chunk;
// grey + alpha and RGBA as 4; grey as 1; 16-bit samples kept.
int opencv_type(png_structp png, png_infop info, int bit_depth, int colour_type) {
  int channels = 1;
  switch (colour_type) {
    case PNG_COLOR_TYPE_RGB:
    case PNG_COLOR_TYPE_PALETTE: {
      png_bytep alpha = nullptr;
      int transparent = 0;
      png_color_16p values = nullptr;
      png_get_tRNS(png, info, &alpha, &transparent, &values);
      channels = transparent > 0 ? 4 : 3;
      break;
    }
    case PNG_COLOR_TYPE_GRAY_ALPHA:
    case PNG_COLOR_TYPE_RGB_ALPHA: channels = 4; break;
    default: channels = 1;
  }
  return CV_MAKETYPE(bit_depth == 16 ? CV_16U : CV_8U, channels);
}

// The decode proper; false on any libpng error. No object with a destructor may live in this frame
// (libpng's errors longjmp out of it): the image and its row pointers are the caller's.
bool read(Reader& r, cv::Mat& img, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_set_read_fn(r.png, &r.input, read_input);
  png_read_info(r.png, r.info);
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;
  png_get_IHDR(r.png, r.info, &width, &height, &bit_depth, &colour_type, nullptr, nullptr, nullptr);
  if (bit_depth > 8 && bit_depth != 16) return false;
  img.create(static_cast<int>(height), static_cast<int>(width), opencv_type(r.png, r.info, bit_depth, colour_type));
  const bool colour = img.channels() > 1;
  png_set_swap(r.png);  // little-endian 16-bit samples (8-bit ones are left alone), as OpenCV
  if (img.channels() < 4) {
    png_set_strip_alpha(r.png);
  } else {
    png_set_tRNS_to_alpha(r.png);
  }
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(r.png);
  if ((colour_type & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(r.png);
  if ((colour_type & PNG_COLOR_MASK_COLOR) && colour) {
    png_set_bgr(r.png);
  } else if (colour) {
    png_set_gray_to_rgb(r.png);
  } else {
    png_set_rgb_to_gray(r.png, 1, 0.299, 0.587);
  }
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  rows.resize(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = img.ptr(static_cast<int>(y));
  png_read_image(r.png, rows.data());
  png_read_end(r.png, r.end);
  return true;
}

struct Writer {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~Writer() { png_destroy_write_struct(&png, &info); }
};

void write_output(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void flush_output(png_structp) {}

bool write(Writer& w, const cv::Mat& img, PngSettings settings, std::vector<unsigned char>& out,
           std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(w.png))) return false;
  png_set_write_fn(w.png, &out, write_output, flush_output);
  const int depth = img.depth() == CV_16U ? 16 : 8;
  const int type = img.channels() == 1 ? PNG_COLOR_TYPE_GRAY : img.channels() == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(w.png, w.info, static_cast<png_uint_32>(img.cols), static_cast<png_uint_32>(img.rows), depth, type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(w.png, settings.level);
  if (settings.imgcodecs) {
    png_set_compression_strategy(w.png, Z_DEFAULT_STRATEGY);  // libpng's filters; OpenCV names the strategy
  } else {
    png_set_filter(w.png, PNG_FILTER_TYPE_BASE, depth == 8 ? PNG_FILTER_NONE : PNG_FILTER_UP);
  }
  png_write_info(w.png, w.info);
  if (depth == 16) png_set_swap(w.png);
  rows.resize(static_cast<std::size_t>(img.rows));
  for (int y = 0; y < img.rows; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(img.ptr(y));
  png_write_image(w.png, rows.data());
  png_write_end(w.png, w.info);
  return true;
}

}  // namespace

cv::Mat decode_png(const std::vector<unsigned char>& bytes) {
  if (cv::Mat fast; decode_png_fast(bytes, fast)) return fast;
  return decode_png_libpng(bytes);
}

cv::Mat decode_png_libpng(const std::vector<unsigned char>& bytes) {
  Reader r;
  r.input = {bytes.data(), bytes.size(), 0};
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning);
  if (!r.png) return {};
  r.info = png_create_info_struct(r.png);
  r.end = png_create_info_struct(r.png);
  if (!r.info || !r.end) return {};
  cv::Mat img;
  std::vector<png_bytep> rows;
  if (!read(r, img, rows)) return {};
  return img;
}

std::vector<unsigned char> encode_png(const cv::Mat& img, PngSettings settings) {
  CV_Assert((img.depth() == CV_8U || img.depth() == CV_16U) && img.channels() != 2 && img.channels() <= 4);
  if (!settings.imgcodecs) return encode_png_fast(img, settings.level);
  Writer w;
  w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning);
  if (w.png) w.info = png_create_info_struct(w.png);
  std::vector<unsigned char> out;
  out.reserve(img.total() * img.elemSize() / 2 + 1024);
  std::vector<png_bytep> rows;
  if (!w.info || !write(w, img, settings, out, rows)) throw std::runtime_error("libpng could not encode the image");
  return out;
}

}  // namespace ss::codecs
