// Fuzzes the mesh loader: any bytes, in any of the formats, must give a valid mesh or an
// ss::InputError, never a crash. The first byte picks the format (file extension), the rest is the file.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "ss/core/check.hpp"
#include "ss/mesh/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const exts[] = {".obj", ".off", ".ply", ".stl", ".om"};
  const std::string ext = exts[data[0] % 5];
  std::string path = "/tmp/ss-fuzz-mesh-XXXXXX" + ext;
  const int fd = ::mkstemps(path.data(), int(ext.size()));
  if (fd < 0) return 0;
  const std::size_t n = size - 1;
  if (n > 0 && ::write(fd, data + 1, n) != static_cast<ssize_t>(n)) {
    ::close(fd);
    ::unlink(path.c_str());
    return 0;
  }
  ::close(fd);
  try {
    const ss::mesh::Mesh mesh = ss::mesh::load(path);
    mesh.check();  // success must mean a renderable mesh (check throws std::invalid_argument otherwise)
  } catch (const ss::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
