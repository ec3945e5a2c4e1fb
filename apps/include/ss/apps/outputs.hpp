// Outputs checked before any work: every app refuses an output it could not write, or two flags
// naming one file, with a usage error (exit code 2) naming the flag, before it reads its inputs.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ss::apps {

// A path and the flag that named it ("--out").
struct NamedPath {
  std::string flag;
  std::string path;
};

// The extension, lower case, with its dot ("" when none): "a/B.PNG" -> ".png".
std::string lower_extension(const std::string& path);

// Refuses (ss::UsageError naming `flag`) an empty path, a path that names a folder, a folder that
// does not exist, or (when `extensions` is not empty) an extension not among them (".png", ...).
void check_output(std::string_view flag, const std::string& path, std::span<const std::string> extensions = {});
// For an output folder: refuses an empty path, an existing file, and a parent folder that does not exist.
void check_output_folder(std::string_view flag, const std::string& path);

// Refuses two outputs naming one file, and an output naming an input (paths compared absolute and
// normalised): "--stats 'a.png': names the file --out writes".
void check_distinct(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

}  // namespace ss::apps
