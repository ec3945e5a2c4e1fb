#include "ss/core/data_paths.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include "ss/core/check.hpp"

namespace fs = std::filesystem;

namespace ss {

namespace {

bool is_bare_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

}  // namespace

std::optional<fs::path> data_dir_above(const fs::path& executable) {
  std::error_code ec;
  for (fs::path dir = executable.parent_path(); !dir.empty(); dir = dir.parent_path()) {
    const fs::path candidate = dir / "share" / "stylespheres";
    if (fs::is_directory(candidate, ec)) return candidate;
    if (dir == dir.parent_path()) break;  // the root
  }
  return std::nullopt;
}

std::optional<fs::path> bundled_data_dir() {
  if (const char* env = std::getenv(kDataDirVariable); env && *env) {
    std::error_code ec;
    if (!fs::is_directory(env, ec)) fail_input(kDataDirVariable, env, "not a folder");
    return fs::path(env);
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);  // Linux: the running program
  if (ec) return std::nullopt;
  return data_dir_above(self);
}

std::vector<std::string> bundled_style_names() {
  std::vector<std::string> names;
  const auto dir = bundled_data_dir();
  if (!dir) return names;
  std::error_code ec;
  for (fs::directory_iterator it(*dir / "styles", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".json") names.push_back(it->path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::optional<fs::path> find_bundled_style(const std::string& style) {
  std::error_code ec;
  if (!is_bare_name(style) || fs::exists(style, ec)) return std::nullopt;
  const auto dir = bundled_data_dir();
  if (!dir) {
    fail_input("style", style,
               "no such file, and no bundled data were found (share/stylespheres above the program, or " +
                   std::string(kDataDirVariable) + ")");
  }
  const fs::path atlas = *dir / "styles" / (style + ".json");
  if (fs::is_regular_file(atlas, ec)) return atlas;
  std::string known;
  for (const std::string& name : bundled_style_names()) known += (known.empty() ? "" : ", ") + name;
  fail_input("style", style,
             "no such file, and no bundled style of that name in '" + (*dir / "styles").string() +
                 "' (bundled: " + (known.empty() ? "none" : known) + ")");
}

}  // namespace ss
