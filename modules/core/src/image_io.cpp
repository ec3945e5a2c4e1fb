#include "ss/core/image_io.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <atomic>
#include <mutex>

#include <fcntl.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>  // the IMWRITE_ and IMREAD_ names only: the codecs are codecs.hpp's
#include <opencv2/imgproc.hpp>

#include "codecs.hpp"
#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/quiet_stderr.hpp"

namespace ss {

namespace {

constexpr int kJpegQuality = 95;

// libpng, libjpeg and OpenCV's imdecode print their own complaints on stderr ("libpng error: IDAT:
// CRC error", "imdecode_(...): can't read data") before we throw a clearer InputError; the apps
// promise one error line, so file descriptor 2 points at /dev/null while a decoder runs.
std::atomic<int> g_saved_stderr{-1};

class QuietStderr {
 public:
  QuietStderr() : lock_(mutex()) {
    saved_ = ::dup(2);
    g_saved_stderr.store(saved_);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      g_saved_stderr.store(-1);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

using codecs::be32;
std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
         (std::uint32_t(p[3]) << 24);
}

// `whole`: b is the whole file, whose completeness is checked too; else its first bytes only.
ImageInfo probe_png(const std::vector<unsigned char>& b, const std::string& path, bool whole) {
  if (b.size() < 33 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) {
    fail_input("image", path, "truncated PNG (no complete IHDR header)");
  }
  ImageInfo info{ImageFormat::Png};
  const std::uint32_t w = be32(&b[16]), h = be32(&b[20]);
  if (w > 1u << 30 || h > 1u << 30) fail_input("image", path, "corrupted PNG header (absurd size)");
  info.width = static_cast<int>(w);
  info.height = static_cast<int>(h);
  info.bit_depth = b[24];
  switch (b[25]) {
    case 0: info.channels = 1; break;
    case 2: info.channels = 3; break;
    case 3: info.channels = 3; info.bit_depth = 8; break;  // palette
    case 4: info.channels = 2; break;
    case 6: info.channels = 4; break;
    default: fail_input("image", path, "corrupted PNG header (unknown colour type)");
  }
  if (!whole) return info;
  // A complete PNG ends with an IEND chunk; without it the decoder would return part of an image.
  static const unsigned char iend[] = {'I', 'E', 'N', 'D'};
  bool complete = false;
  for (std::size_t i = b.size() >= 12 ? b.size() - 12 : 0; i + 4 <= b.size() && !complete; ++i) {
    complete = std::memcmp(&b[i], iend, 4) == 0;
  }
  if (!complete) fail_input("image", path, "truncated PNG (no IEND chunk)");
  return info;
}

ImageInfo probe_jpeg(const std::vector<unsigned char>& b, const std::string& path, bool whole) {
  ImageInfo info{ImageFormat::Jpeg};
  std::size_t i = 2;
  bool have_frame = false;
  std::size_t scan_start = 0;
  while (i + 4 <= b.size()) {
    if (b[i] != 0xFF) fail_input("image", path, "corrupted JPEG (bad marker)");
    const unsigned char marker = b[i + 1];
    if (marker == 0xFF) { ++i; continue; }                      // fill byte
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) { i += 2; continue; }
    const std::size_t len = (std::size_t(b[i + 2]) << 8) | b[i + 3];
    if (len < 2 || i + 2 + len > b.size()) fail_input("image", path, "truncated JPEG (segment runs past the end)");
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof && !have_frame) {
      if (len < 8) fail_input("image", path, "corrupted JPEG (short frame header)");
      info.bit_depth = b[i + 4];
      info.height = (b[i + 5] << 8) | b[i + 6];
      info.width = (b[i + 7] << 8) | b[i + 8];
      info.channels = b[i + 9];
      have_frame = true;
    }
    if (marker == 0xDA) { scan_start = i + 2 + len; break; }   // start of scan: entropy data follows
    i += 2 + len;
  }
  if (!have_frame) fail_input("image", path, "truncated or corrupted JPEG (no frame header)");
  if (!whole) return info;
  if (scan_start == 0) fail_input("image", path, "truncated JPEG (no image data)");
  // The image must end with an end-of-image marker after its scan; libjpeg would otherwise fill
  // the missing part with grey and only warn.
  bool eoi = false;
  for (std::size_t k = b.size() - 1; k > scan_start && !eoi; --k) eoi = b[k - 1] == 0xFF && b[k] == 0xD9;
  if (!eoi) fail_input("image", path, "truncated JPEG (no end-of-image marker)");
  if (info.bit_depth != 8) fail_input("image", path, std::to_string(info.bit_depth) + "-bit JPEG is not supported");
  if (info.channels != 1 && info.channels != 3 && info.channels != 4) {
    fail_input("image", path, "JPEG with " + std::to_string(info.channels) + " components is not supported");
  }
  return info;
}

ImageInfo probe_bmp(const std::vector<unsigned char>& b, const std::string& path) {
  if (b.size() < 30) fail_input("image", path, "truncated BMP header");
  ImageInfo info{ImageFormat::Bmp};
  const auto w = static_cast<std::int32_t>(le32(&b[18]));
  const auto h = static_cast<std::int32_t>(le32(&b[22]));
  if (w <= 0 || h == 0 || h == INT32_MIN) fail_input("image", path, "corrupted BMP header (bad size)");
  info.width = w;
  info.height = h < 0 ? -h : h;
  const int bpp = b[28] | (b[29] << 8);
  info.channels = bpp == 32 ? 4 : (bpp <= 8 ? 1 : 3);
  return info;
}

// OpenEXR: magic, version, then attributes "name\0type\0<int32 size><value>" up to an empty name.
ImageInfo probe_exr(const std::vector<unsigned char>& b, const std::string& path, bool whole) {
  ImageInfo info{ImageFormat::Exr};
  info.bit_depth = 32;
  std::size_t i = 8;
  auto read_cstr = [&](std::string& out) {
    out.clear();
    while (i < b.size() && b[i] != 0 && out.size() < 256) out.push_back(static_cast<char>(b[i++]));
    if (i >= b.size() || b[i] != 0) fail_input("image", path, "truncated or corrupted EXR header");
    ++i;
  };
  bool have_window = false;
  int nchannels = 0;
  int compression = 3;                  // OpenEXR's code; a header without one reads as ZIP (3)
  std::uint32_t tile_w = 0, tile_h = 0;  // set for tiled files
  std::string name, type;
  for (int attr = 0; attr < 1000; ++attr) {
    read_cstr(name);
    if (name.empty()) break;
    read_cstr(type);
    if (i + 4 > b.size()) fail_input("image", path, "truncated EXR header");
    const std::uint32_t size = le32(&b[i]);
    i += 4;
    if (size > b.size() - i) fail_input("image", path, "truncated EXR header (attribute runs past the end)");
    if (name == "dataWindow" && type == "box2i" && size == 16) {
      const auto x0 = static_cast<std::int32_t>(le32(&b[i])), y0 = static_cast<std::int32_t>(le32(&b[i + 4]));
      const auto x1 = static_cast<std::int32_t>(le32(&b[i + 8])), y1 = static_cast<std::int32_t>(le32(&b[i + 12]));
      const std::int64_t w = std::int64_t(x1) - x0 + 1, h = std::int64_t(y1) - y0 + 1;
      if (w <= 0 || h <= 0 || w > (1 << 30) || h > (1 << 30)) fail_input("image", path, "corrupted EXR header (bad data window)");
      info.width = static_cast<int>(w);
      info.height = static_cast<int>(h);
      have_window = true;
    } else if (name == "compression" && type == "compression" && size == 1) {
      compression = b[i];
    } else if (name == "tiles" && type == "tiledesc" && size == 9) {
      tile_w = le32(&b[i]);
      tile_h = le32(&b[i + 4]);
    } else if (name == "channels" && type == "chlist") {
      // entries: name\0, int32 pixel type, uint8 pLinear, 3 reserved, int32 xs, int32 ys; then \0
      std::size_t k = i;
      while (k < i + size && b[k] != 0) {
        while (k < i + size && b[k] != 0) ++k;
        k += 1 + 16;
        ++nchannels;
      }
    }
    i += size;
  }
  if (!have_window) fail_input("image", path, "corrupted EXR header (no data window)");
  info.channels = nchannels > 0 ? nchannels : 3;
  if (!whole) return info;
  // Every chunk (a block of scanlines, or a tile) needs an 8-byte entry in the offset table after
  // the header and at least 8 bytes of its own: a file too short for the chunks its size implies
  // is truncated. Refused here, before the decoder allocates the declared size (fuzz finding: a
  // 197-byte file declaring 513 x 147713 took 19 s and ~1 GiB inside OpenCV).
  {
    std::int64_t chunks = 0;
    if (tile_w > 0 && tile_h > 0) {
      chunks = ((std::int64_t(info.width) + tile_w - 1) / tile_w) * ((std::int64_t(info.height) + tile_h - 1) / tile_h);
    } else {
      static const int lines_per_chunk[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
      const int lines = compression >= 0 && compression <= 9 ? lines_per_chunk[compression] : 256;
      chunks = (std::int64_t(info.height) + lines - 1) / lines;
    }
    // The pixel data cannot shrink below what the codec's best ratio allows (half-float channels,
    // the smallest): none 1:1, RLE 1:256, zlib-based (ZIPS, ZIP, PXR24) 1:2048, B44/B44A 1:32; PIZ
    // and DWA are not bounded here. (Fuzz finding: 200 bytes declaring 8.5 M x 2 px, ZIP: 11 s.)
    static const double max_ratio[] = {1, 256, 2048, 2048, 0, 2048, 32, 32, 0, 0};
    const std::int64_t raw = std::int64_t(info.width) * info.height * std::max(nchannels, 1) * 2;
    const double ratio = compression >= 0 && compression <= 9 ? max_ratio[compression] : 0;
    if (ratio > 0 && double(b.size() - i) < double(raw) / ratio) {
      fail_input("image", path,
                 "truncated EXR (" + std::to_string(b.size()) + " bytes cannot hold " + std::to_string(info.width) + "x" +
                     std::to_string(info.height) + " pixels with its compression)");
    }
    if (std::int64_t(b.size() - i) < 16 * chunks) {
      fail_input("image", path,
                 "truncated EXR (" + std::to_string(b.size()) + " bytes cannot hold the " + std::to_string(chunks) +
                     " chunks of a " + std::to_string(info.width) + "x" + std::to_string(info.height) + " image)");
    }
  }
  return info;
}

// OpenCV keeps its EXR codec off unless this is set (CVE history); we parse the header ourselves
// and bound the size first, so we enable it for our own loads.
void enable_exr_codec() {
  static const bool once = [] {
    ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
    return true;
  }();
  (void)once;
}

struct Decoded {
  cv::Mat color;  // BGR/BGRA/gray as OpenCV decodes it, any depth
  ImageInfo info;
};

Decoded decode(const std::string& path) {
  const std::vector<unsigned char> bytes = read_file(path, "image");
  Decoded d{cv::Mat(), probe_image(bytes, path)};
  if (d.info.format == ImageFormat::Png) {
    d.color = codecs::decode_png(bytes);
  } else if (d.info.format == ImageFormat::Jpeg) {
    d.color = codecs::decode_jpeg(bytes);
  } else {
    if (d.info.format == ImageFormat::Exr) enable_exr_codec();
    try {
      const QuietStderr quiet;
      d.color = codecs::opencv_decode(bytes);
    } catch (const cv::Exception& e) {
      fail_input("image", path, "cannot decode: " + e.msg);
    }
  }
  if (d.color.empty()) fail_input("image", path, "cannot decode (corrupted or unsupported data)");
  if (d.color.cols != d.info.width || d.color.rows != d.info.height) {
    fail_input("image", path, "decoded size differs from the header (corrupted file)");
  }
  return d;
}

// Splits a decoded image into RGB (same depth) and optional alpha.
void split_rgb_alpha(const cv::Mat& in, cv::Mat& rgb, cv::Mat* alpha) {
  cv::Mat a;
  switch (in.channels()) {
    case 1: cv::cvtColor(in, rgb, cv::COLOR_GRAY2RGB); break;
    case 2: {
      std::vector<cv::Mat> ch;
      cv::split(in, ch);
      cv::cvtColor(ch[0], rgb, cv::COLOR_GRAY2RGB);
      a = ch[1];
      break;
    }
    case 3: cv::cvtColor(in, rgb, cv::COLOR_BGR2RGB); break;
    case 4: {
      cv::cvtColor(in, rgb, cv::COLOR_BGRA2RGB);
      cv::extractChannel(in, a, 3);
      break;
    }
    default: throw InputError("unsupported channel count");
  }
  if (alpha) *alpha = a;
}

cv::Mat to_8bit(const cv::Mat& m) {
  if (m.empty() || m.depth() == CV_8U) return m;
  cv::Mat out;
  m.convertTo(out, CV_MAKETYPE(CV_8U, m.channels()), 255.0 / 65535.0);
  return out;
}

}  // namespace

int stderr_fd_for_signal_handler() {
  const int fd = g_saved_stderr.load();
  return fd >= 0 ? fd : 2;
}

namespace {

// probe_image, of the whole file (`whole`) or of its first bytes (image_size).
ImageInfo probe(const std::vector<unsigned char>& b, const std::string& path, bool whole) {
  static const unsigned char png_sig[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  ImageInfo info{};
  if (b.empty()) fail_input("image", path, "file is empty (0 bytes)");
  if (b.size() >= 8 && std::memcmp(b.data(), png_sig, 8) == 0) {
    info = probe_png(b, path, whole);
  } else if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) {
    info = probe_jpeg(b, path, whole);
  } else if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') {
    info = probe_bmp(b, path);
  } else if (b.size() >= 8 && b[0] == 0x76 && b[1] == 0x2F && b[2] == 0x31 && b[3] == 0x01) {
    info = probe_exr(b, path, whole);
  } else {
    fail_input("image", path, "not a PNG, JPEG, BMP or EXR file");
  }
  if (info.width <= 0 || info.height <= 0) {
    fail_input("image", path, "has zero size (" + std::to_string(info.width) + "x" + std::to_string(info.height) + ")");
  }
  if (std::int64_t(info.width) * info.height > kMaxImagePixels) {
    fail_input("image", path,
               "declares " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                   " pixels; the limit is " + std::to_string(kMaxImagePixels / 1'000'000) + " megapixels");
  }
  if (info.bit_depth != 8 && info.bit_depth != 16 && !(info.format == ImageFormat::Exr) &&
      !(info.format == ImageFormat::Png && info.bit_depth < 8)) {
    fail_input("image", path, std::to_string(info.bit_depth) + "-bit samples are not supported");
  }
  return info;
}

}  // namespace

ImageInfo probe_image(const std::vector<unsigned char>& b, const std::string& path) { return probe(b, path, true); }

std::optional<cv::Size> image_size(const std::string& path) {
  std::vector<unsigned char> head(64 * 1024);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return std::nullopt;
  const std::size_t capacity = head.size();
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::fclose(f);
  try {
    const ImageInfo info = probe(head, path, head.size() < capacity);  // the header only, unless it is the whole file
    return cv::Size(info.width, info.height);
  } catch (const InputError&) {  // a header beyond the first 64 KB, or a bad file: the load says which
    return std::nullopt;
  }
}

cv::Mat load_rgb8(const std::string& path, cv::Mat* alpha) {
  Decoded d = decode(path);
  if (d.color.depth() == CV_32F || d.color.depth() == CV_64F) {
    fail_input("image", path, "is a float (HDR) image; an 8- or 16-bit colour image is expected here");
  }
  cv::Mat rgb;
  split_rgb_alpha(to_8bit(d.color), rgb, alpha);
  return rgb;
}

cv::Mat load_rgb32f(const std::string& path, cv::Mat* alpha) {
  Decoded d = decode(path);
  cv::Mat rgb;
  split_rgb_alpha(d.color, rgb, alpha);
  const double scale = rgb.depth() == CV_8U ? 1.0 / 255.0 : rgb.depth() == CV_16U ? 1.0 / 65535.0 : 1.0;
  cv::Mat f;
  rgb.convertTo(f, CV_32FC3, scale);
  if (alpha && !alpha->empty() && alpha->depth() != CV_8U) {
    cv::Mat a8;
    alpha->convertTo(a8, CV_8U, alpha->depth() == CV_16U ? 255.0 / 65535.0 : 255.0);
    *alpha = a8;
  }
  return f;
}

cv::Mat load_gray8(const std::string& path) {
  Decoded d = decode(path);
  if (d.color.depth() == CV_32F) fail_input("image", path, "is a float image; an 8- or 16-bit mask is expected");
  cv::Mat m = to_8bit(d.color), gray;
  switch (m.channels()) {
    case 1: gray = m; break;
    case 2: cv::extractChannel(m, gray, 0); break;
    case 3: cv::cvtColor(m, gray, cv::COLOR_BGR2GRAY); break;
    default: cv::cvtColor(m, gray, cv::COLOR_BGRA2GRAY); break;
  }
  return gray;
}

void write_image(const std::string& path, const cv::Mat& img) {
  if (img.empty()) throw std::invalid_argument("write_image: empty image for '" + path + "'");
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".exr" && ext != ".bmp") {
    throw std::invalid_argument("output '" + path + "': extension '" + ext + "': expected .png, .jpg, .bmp or .exr");
  }
  if (img.channels() != 1 && img.channels() != 3 && img.channels() != 4) {
    throw std::invalid_argument("write_image: unsupported channel count for '" + path + "'");
  }
  std::vector<unsigned char> bytes;
  try {
    if (ext == ".png" && (img.depth() == CV_8U || img.depth() == CV_16U)) {
      bytes = codecs::encode_png(img);
    } else if ((ext == ".jpg" || ext == ".jpeg") && img.depth() == CV_8U) {
      bytes = codecs::encode_jpeg(img, kJpegQuality);
    } else {  // EXR, BMP, and what only OpenCV converts (other depths)
      cv::Mat bgr;
      switch (img.channels()) {
        case 1: bgr = img; break;
        case 3: cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR); break;
        default: cv::cvtColor(img, bgr, cv::COLOR_RGBA2BGRA); break;
      }
      if (ext == ".exr") enable_exr_codec();
      std::vector<int> params;
      if (ext == ".png") params = {cv::IMWRITE_PNG_COMPRESSION, codecs::kPngFast.level};
      if (ext == ".jpg" || ext == ".jpeg") params = {cv::IMWRITE_JPEG_QUALITY, kJpegQuality};
      if (!codecs::opencv_encode(ext, bgr, bytes, params)) bytes.clear();
    }
  } catch (const cv::Exception& e) {
    throw std::runtime_error("output '" + path + "': cannot encode the image as " + ext + ": " + e.msg);
  } catch (const std::runtime_error& e) {  // a codec library failed, or could not be loaded
    throw std::runtime_error("output '" + path + "': cannot encode the image as " + ext + ": " + e.what());
  }
  if (bytes.empty()) throw std::runtime_error("output '" + path + "': cannot encode the image as " + ext);
  write_file_atomic(path, bytes.data(), bytes.size());
}

struct QuietStderrScope::Impl {
  QuietStderr quiet;
};
QuietStderrScope::QuietStderrScope() : impl_(std::make_unique<Impl>()) {}
QuietStderrScope::~QuietStderrScope() = default;

}  // namespace ss
