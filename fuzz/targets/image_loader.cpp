// Fuzzes the image loader: any bytes must give an image or an ss::InputError, never a crash.
#include <cstdint>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "ss/core/check.hpp"
#include "ss/core/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The loader reads files; give it one (in memory would skip read_file's checks).
  char path[] = "/tmp/ss-fuzz-image-XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd < 0) return 0;
  if (size > 0 && ::write(fd, data, size) != static_cast<ssize_t>(size)) {
    ::close(fd);
    ::unlink(path);
    return 0;
  }
  ::close(fd);
  try {
    cv::Mat alpha;
    const cv::Mat rgb = ss::load_rgb8(path, &alpha);
    if (rgb.empty() || rgb.type() != CV_8UC3) std::abort();  // success must mean a usable image
  } catch (const ss::InputError&) {
  }
  try {
    (void)ss::load_rgb32f(path);
  } catch (const ss::InputError&) {
  }
  ::unlink(path);
  return 0;
}
