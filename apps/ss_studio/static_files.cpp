#include "static_files.hpp"

#include <fstream>
#include <sstream>

#include <unistd.h>

#include "ss/apps/outputs.hpp"
#include "ss/core/check.hpp"

namespace ss::studio {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxFileBytes = 8u << 20;

std::string type_of(const std::string& ext) {
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  return "";
}

fs::path executable() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec);
}

}  // namespace

StaticFiles StaticFiles::read(const fs::path& folder) {
  StaticFiles s;
  std::error_code ec;
  const fs::path root = fs::canonical(folder, ec);
  if (ec) ss::fail_input("web folder", folder.string(), "cannot be opened");
  for (fs::recursive_directory_iterator it(root, fs::directory_options::none, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (it->is_symlink(ec) || !it->is_regular_file(ec)) continue;
    const std::string type = type_of(ss::apps::lower_extension(it->path().string()));
    if (type.empty() || it->file_size(ec) > kMaxFileBytes) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    s.files_["/" + fs::relative(it->path(), root).generic_string()] = {body.str(), type};
  }
  if (!s.files_.count("/index.html")) ss::fail_input("web folder", folder.string(), "has no index.html");
  return s;
}

const StaticFile* StaticFiles::find(const std::string& path) const {
  const auto it = files_.find(path == "/" ? "/index.html" : path);
  return it == files_.end() ? nullptr : &it->second;
}

fs::path find_web_folder(const std::string& given, const fs::path& data) {
  if (!given.empty()) return given;
  std::error_code ec;
  const fs::path beside = executable().parent_path() / "web";
  if (fs::is_regular_file(beside / "index.html", ec)) return beside;
  return data / "studio";
}

}  // namespace ss::studio
