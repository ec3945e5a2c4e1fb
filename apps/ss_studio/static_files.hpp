// The page's files, read into memory once at start from the web folder: a request names one of
// them by its path below the folder, and nothing else is ever opened. Only regular files with a
// known type (html, css, js, svg, png, ico) are served; links, and anything resolving outside the
// folder, are left out.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace ss::studio {

struct StaticFile {
  std::string body;
  std::string content_type;
};

class StaticFiles {
 public:
  // Throws ss::InputError when the folder has no index.html.
  static StaticFiles read(const std::filesystem::path& folder);
  // The file at a request's (decoded) path ("/" is /index.html), or nullptr.
  const StaticFile* find(const std::string& path) const;
  std::size_t size() const { return files_.size(); }

 private:
  std::map<std::string, StaticFile> files_;  // "/index.html", "/js/view.js", ...
};

// Where the page is: `given` when not empty, else web/ beside the program (the build tree), else
// studio/ in the data folder (an install: share/stylespheres/studio).
std::filesystem::path find_web_folder(const std::string& given, const std::filesystem::path& data);

}  // namespace ss::studio
