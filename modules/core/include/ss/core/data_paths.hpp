// Where the bundled data live (styles/*.json+png, meshes/*.obj), so that an installed app finds
// them without the source tree: the folder SS_DATA_DIR names, else the nearest share/stylespheres
// in the folders above the running executable (<prefix>/bin/app -> <prefix>/share/stylespheres;
// the build tree links <build>/share/stylespheres to the source's data/).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ss {

inline constexpr const char* kDataDirVariable = "SS_DATA_DIR";

// The bundled data folder, or nullopt when there is none. Throws InputError when SS_DATA_DIR is
// set but does not name a folder (an override that is wrong should not be ignored).
std::optional<std::filesystem::path> bundled_data_dir();

// The same search from a given executable path, without the environment (for tests).
std::optional<std::filesystem::path> data_dir_above(const std::filesystem::path& executable);

// The names of the bundled styles (atlas JSON files in <data>/styles), sorted.
std::vector<std::string> bundled_style_names();

// A style named on a command line: nullopt when `style` is an existing file or not a bare name
// (letters, digits, '_', '-'), which its loader takes as a path; else the bundled atlas
// <data>/styles/<style>.json. Throws InputError for a bare name that matches no bundled style,
// listing the ones there are.
std::optional<std::filesystem::path> find_bundled_style(const std::string& style);

}  // namespace ss
