// JPEG through libjpeg(-turbo): the decoder makes the calls OpenCV's JpegDecoder makes for
// IMREAD_UNCHANGED (its suspending memory source, RGB or CMYK out, its CMYK conversion), the
// encoder those of its JpegEncoder.
#include <csetjmp>
#include <cstdio>  // jpeglib.h needs FILE
#include <cstring>
#include <stdexcept>
#include <vector>

#include <jpeglib.h>

#include "codecs.hpp"

namespace ss::codecs {
namespace {

struct Errors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
};

// Errors longjmp back to the setjmp of the caller; warnings and messages print nothing.
void on_error(j_common_ptr info) { std::longjmp(reinterpret_cast<Errors*>(info->err)->jump, 1); }
void on_message(j_common_ptr) {}

Errors* quiet_errors(Errors& e) {
  jpeg_std_error(&e.manager);
  e.manager.error_exit = on_error;
  e.manager.output_message = on_message;
  return &e;
}

// OpenCV's memory source: the whole file in one buffer, and a suspension (not a made-up end of
// image) when the data runs out.
struct Source {
  jpeg_source_mgr manager;
  long skip;
};
void source_stub(j_decompress_ptr) {}
boolean source_fill(j_decompress_ptr) { return FALSE; }
void source_skip(j_decompress_ptr info, long n) {
  auto* s = reinterpret_cast<Source*>(info->src);
  if (n > static_cast<long>(s->manager.bytes_in_buffer)) {
    s->skip = n - static_cast<long>(s->manager.bytes_in_buffer);
    s->manager.next_input_byte += s->manager.bytes_in_buffer;
    s->manager.bytes_in_buffer = 0;
  } else {
    s->manager.bytes_in_buffer -= static_cast<std::size_t>(n);
    s->manager.next_input_byte += n;
    s->skip = 0;
  }
}

struct Decoder {
  jpeg_decompress_struct info{};
  Errors errors{};
  Source source{};
  bool created = false;
  bool rows_read = false;  // every row decoded: an error after it (at the end) keeps the image
  ~Decoder() {
    if (created) jpeg_destroy_decompress(&info);
  }
};

// OpenCV's CMYK (Adobe's inverted) to BGR and to grey.
void cmyk_to_bgr(const unsigned char* cmyk, unsigned char* bgr, int width) {
  for (int i = 0; i < width; ++i, bgr += 3, cmyk += 4) {
    const int c = cmyk[0], m = cmyk[1], y = cmyk[2], k = cmyk[3];
    bgr[2] = static_cast<unsigned char>(k - ((255 - c) * k >> 8));
    bgr[1] = static_cast<unsigned char>(k - ((255 - m) * k >> 8));
    bgr[0] = static_cast<unsigned char>(k - ((255 - y) * k >> 8));
  }
}

// The decode proper; false on a libjpeg error before every row is read (as OpenCV, which keeps
// the image when only jpeg_finish_decompress fails). The image and the row buffer are the caller's
// (libjpeg's errors longjmp out of this frame).
bool read(Decoder& d, const std::vector<unsigned char>& bytes, cv::Mat& img, std::vector<unsigned char>& row) {
  d.info.err = &quiet_errors(d.errors)->manager;
  if (setjmp(d.errors.jump)) return d.rows_read;
  jpeg_create_decompress(&d.info);
  d.created = true;
  d.info.src = &d.source.manager;
  d.source.manager.init_source = source_stub;
  d.source.manager.fill_input_buffer = source_fill;
  d.source.manager.skip_input_data = source_skip;
  d.source.manager.resync_to_restart = jpeg_resync_to_restart;
  d.source.manager.term_source = source_stub;
  d.source.manager.next_input_byte = bytes.data();
  d.source.manager.bytes_in_buffer = bytes.size();
  jpeg_read_header(&d.info, TRUE);
  const int width = static_cast<int>(d.info.image_width), height = static_cast<int>(d.info.image_height);
  if (width <= 0 || height <= 0) return false;
  const bool colour = d.info.num_components > 1, cmyk = d.info.num_components == 4;
  img.create(height, width, colour ? CV_8UC3 : CV_8UC1);
  d.info.out_color_space = cmyk ? JCS_CMYK : colour ? JCS_RGB : JCS_GRAYSCALE;
  d.info.out_color_components = cmyk ? 4 : colour ? 3 : 1;
  jpeg_start_decompress(&d.info);
  row.resize(static_cast<std::size_t>(width) * 4);
  JSAMPROW rows[1] = {row.data()};
  for (int y = 0; y < height; ++y) {
    jpeg_read_scanlines(&d.info, rows, 1);
    unsigned char* out = img.ptr(y);
    if (cmyk) {
      cmyk_to_bgr(row.data(), out, width);
    } else if (colour) {
      for (int x = 0; x < width; ++x) {
        out[3 * x] = row[3 * x + 2];
        out[3 * x + 1] = row[3 * x + 1];
        out[3 * x + 2] = row[3 * x];
      }
    } else {
      std::memcpy(out, row.data(), static_cast<std::size_t>(width));
    }
  }
  d.rows_read = true;
  jpeg_finish_decompress(&d.info);
  return true;
}

// The encoder's output: the whole file in a vector.
struct Destination {
  jpeg_destination_mgr manager;
  std::vector<unsigned char>* out;
  std::vector<unsigned char> buffer;
};
void destination_init(j_compress_ptr) {}
boolean destination_empty(j_compress_ptr info) {
  auto* d = reinterpret_cast<Destination*>(info->dest);
  d->out->insert(d->out->end(), d->buffer.begin(), d->buffer.end());
  d->manager.next_output_byte = d->buffer.data();
  d->manager.free_in_buffer = d->buffer.size();
  return TRUE;
}
void destination_term(j_compress_ptr info) {
  auto* d = reinterpret_cast<Destination*>(info->dest);
  d->out->insert(d->out->end(), d->buffer.begin(), d->buffer.end() - static_cast<std::ptrdiff_t>(d->manager.free_in_buffer));
}

struct Encoder {
  jpeg_compress_struct info{};
  Errors errors{};
  Destination destination{};
  bool created = false;
  ~Encoder() {
    if (created) jpeg_destroy_compress(&info);
  }
};

bool write(Encoder& e, const cv::Mat& img, int quality, std::vector<unsigned char>& row) {
  e.info.err = &quiet_errors(e.errors)->manager;
  if (setjmp(e.errors.jump)) return false;
  jpeg_create_compress(&e.info);
  e.created = true;
  e.info.dest = &e.destination.manager;
  e.destination.manager.init_destination = destination_init;
  e.destination.manager.empty_output_buffer = destination_empty;
  e.destination.manager.term_destination = destination_term;
  e.destination.manager.next_output_byte = e.destination.buffer.data();
  e.destination.manager.free_in_buffer = e.destination.buffer.size();
  e.info.image_width = static_cast<JDIMENSION>(img.cols);
  e.info.image_height = static_cast<JDIMENSION>(img.rows);
  const int channels = img.channels() > 1 ? 3 : 1;
  e.info.input_components = channels;
  e.info.in_color_space = channels > 1 ? JCS_RGB : JCS_GRAYSCALE;
  jpeg_set_defaults(&e.info);
  e.info.restart_interval = 0;
  jpeg_set_quality(&e.info, quality, TRUE);  // baseline-JPEG tables
  jpeg_start_compress(&e.info, TRUE);
  row.resize(static_cast<std::size_t>(img.cols) * 3);
  for (int y = 0; y < img.rows; ++y) {
    const unsigned char* in = img.ptr(y);
    JSAMPROW rows[1] = {const_cast<unsigned char*>(in)};
    if (img.channels() == 4) {  // alpha dropped
      for (int x = 0; x < img.cols; ++x) std::memcpy(&row[3 * static_cast<std::size_t>(x)], in + 4 * x, 3);
      rows[0] = row.data();
    }
    jpeg_write_scanlines(&e.info, rows, 1);
  }
  jpeg_finish_compress(&e.info);
  return true;
}

}  // namespace

cv::Mat decode_jpeg(const std::vector<unsigned char>& bytes) {
  Decoder d;
  cv::Mat img;
  std::vector<unsigned char> row;
  if (!read(d, bytes, img, row)) return {};
  return img;
}

std::vector<unsigned char> encode_jpeg(const cv::Mat& img, int quality) {
  CV_Assert(img.depth() == CV_8U && (img.channels() == 1 || img.channels() == 3 || img.channels() == 4));
  Encoder e;
  std::vector<unsigned char> out, row;
  e.destination.out = &out;
  e.destination.buffer.resize(1 << 16);
  if (!write(e, img, quality, row)) throw std::runtime_error("libjpeg could not encode the image");
  return out;
}

}  // namespace ss::codecs
