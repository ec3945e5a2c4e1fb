// The registry of LoadOptions' fields (ss/core/fields.hpp), read by the apps' mesh flags,
// analogy_render's --stats, the Python MeshLoadOptions attributes and the docs. The ranges are
// those LoadOptions::check() enforces (a test holds them to it). The vertex-normal mode's flag is
// --vertex-normals: --normals names an input normal map in analogy_render.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "ss/core/fields.hpp"
#include "ss/mesh/mesh.hpp"

namespace ss::mesh {

inline constexpr std::string_view kLoadGroup = "mesh";
inline constexpr std::array<std::string_view, 3> kNormalModeNames{"angle", "area", "face"};
inline constexpr std::array<std::string_view, 2> kUpAxisNames{"y", "z"};

inline constexpr std::array kLoadFields{
    ss::fields::field<&LoadOptions::weld>({.name = "weld", .group = kLoadGroup,
                                           .help = "merge vertices closer than the weld tolerance (a file's split seams)"}),
    ss::fields::field<&LoadOptions::weld_tolerance>({.name = "weld_tolerance", .group = kLoadGroup,
                                                     .help = "weld distance",
                                                     .expected = "a fraction of the bounding-box diagonal in [0, 0.01]",
                                                     .range = {.min = 0, .max = 0.01}}),
    ss::fields::field<&LoadOptions::normals>({.name = "normals", .flag = "vertex-normals", .group = kLoadGroup,
                                              .help = "vertex normals: faces weighted by corner angle or area, or flat",
                                              .choices = kNormalModeNames}),
    ss::fields::field<&LoadOptions::crease_angle_deg>({.name = "crease_angle_deg", .group = kLoadGroup,
                                                       .help = "split the normals where faces meet at more than this angle",
                                                       .expected = "degrees in (0, 180]; 180 keeps every edge smooth",
                                                       .range = {.min = 0, .max = 180, .min_open = true}}),
    ss::fields::field<&LoadOptions::up_axis>({.name = "up_axis", .group = kLoadGroup,
                                              .help = "the file's axis that points up (z: CAD, STL and Blender exports)",
                                              .choices = kUpAxisNames}),
};

inline constexpr std::span<const ss::fields::Field<LoadOptions>> load_fields() { return kLoadFields; }

}  // namespace ss::mesh
