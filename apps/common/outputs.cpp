#include "ss/apps/outputs.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "ss/core/exit_codes.hpp"

namespace fs = std::filesystem;

namespace ss::apps {

namespace {

std::string quoted(std::string_view flag, const std::string& path) { return std::string(flag) + " '" + path + "'"; }

std::string identity(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (ec ? fs::path(path) : p).lexically_normal().string();
}

void check_folder_of(std::string_view flag, const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw ss::UsageError(quoted(flag, path) + ": folder '" + parent.string() + "' does not exist");
  }
}

}  // namespace

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_output(std::string_view flag, const std::string& path, std::span<const std::string> extensions) {
  if (path.empty()) throw ss::UsageError(std::string(flag) + ": an empty path");
  std::error_code ec;
  if (fs::is_directory(path, ec) || path.back() == '/') throw ss::UsageError(quoted(flag, path) + ": is a folder, expected a file");
  if (!extensions.empty()) {
    const std::string ext = lower_extension(path);
    if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
      std::string list;
      for (std::size_t i = 0; i < extensions.size(); ++i) {
        list += (i == 0 ? "" : i + 1 == extensions.size() ? " or " : ", ") + extensions[i];
      }
      throw ss::UsageError(quoted(flag, path) + ": extension '" + ext + "': expected " + list);
    }
  }
  check_folder_of(flag, path);
}

void check_output_folder(std::string_view flag, const std::string& path) {
  if (path.empty()) throw ss::UsageError(std::string(flag) + ": an empty path");
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec)) throw ss::UsageError(quoted(flag, path) + ": is a file, expected a folder");
  std::string trimmed = path;
  while (trimmed.size() > 1 && trimmed.back() == '/') trimmed.pop_back();
  check_folder_of(flag, trimmed);
}

void check_distinct(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  std::map<std::string, std::string> read, written;  // identity -> flag
  for (const auto& in : inputs) {
    if (!in.path.empty()) read.emplace(identity(in.path), in.flag);
  }
  for (const auto& out : outputs) {
    if (out.path.empty()) continue;
    const std::string id = identity(out.path);
    if (const auto r = read.find(id); r != read.end()) {
      throw ss::UsageError(quoted(out.flag, out.path) + ": names the file " + r->second + " reads");
    }
    const auto [it, fresh] = written.emplace(id, out.flag);
    if (!fresh) throw ss::UsageError(quoted(out.flag, out.path) + ": names a file " + it->second + " also writes");
  }
}

}  // namespace ss::apps
