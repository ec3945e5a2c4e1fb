// Fuzzes the atlas JSON reader: any JSON text (beside a valid atlas PNG) must give an atlas that
// passes check() or an ss::InputError, never a crash or a read outside the folder.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "ss/core/atlas.hpp"
#include "ss/core/check.hpp"
#include "ss/core/image_io.hpp"

namespace {
const std::string& folder() {
  static const std::string dir = [] {
    std::string d = "/tmp/ss-fuzz-atlas-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    cv::Mat img(48, 48, CV_8UC3, cv::Scalar(200, 190, 180));
    ss::write_image(d + "/a.png", img);
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = folder() + "/a.json";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const ss::StyleAtlas atlas = ss::load_atlas(path);
    atlas.check();
  } catch (const ss::InputError&) {
  }
  return 0;
}
