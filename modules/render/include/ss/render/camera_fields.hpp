// The registry of CameraOptions' fields (ss/core/fields.hpp), read by the apps' camera flags,
// analogy_render's --stats, the Python Camera attributes and the docs. The ranges are those
// CameraOptions::check() enforces (a test holds them to it). Groups: kCameraGroup for the view,
// kMeshGroup for fill (how large the mesh is framed), beside the mesh's load options.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "ss/core/fields.hpp"
#include "ss/render/camera.hpp"

namespace ss::render {

inline constexpr std::string_view kCameraGroup = "camera";
inline constexpr std::string_view kMeshGroup = "mesh";

inline constexpr std::array kCameraFields{
    ss::fields::field<&CameraOptions::width>({.name = "width", .group = kCameraGroup, .help = "image width, px",
                                              .expected = "1 to 8192 px", .range = {.min = 1, .max = 8192}}),
    ss::fields::field<&CameraOptions::height>({.name = "height", .group = kCameraGroup, .help = "image height, px",
                                               .expected = "1 to 8192 px", .range = {.min = 1, .max = 8192}}),
    ss::fields::field<&CameraOptions::azimuth>({.name = "azimuth", .group = kCameraGroup,
                                                .help = "camera azimuth about the y axis, degrees",
                                                .expected = "a finite angle in degrees"}),
    ss::fields::field<&CameraOptions::elevation>({.name = "elevation", .group = kCameraGroup,
                                                  .help = "camera elevation above the horizontal, degrees",
                                                  .expected = "degrees from -90 to 90",
                                                  .range = {.min = -90, .max = 90}}),
    ss::fields::field<&CameraOptions::fov>({.name = "fov", .group = kCameraGroup,
                                            .help = "perspective field of view across the smaller side, degrees",
                                            .expected = "degrees from 1 to 150", .range = {.min = 1, .max = 150}}),
    ss::fields::field<&CameraOptions::ortho>({.name = "ortho", .group = kCameraGroup,
                                              .help = "orthographic camera (fov unused)"}),
    ss::fields::field<&CameraOptions::roll>({.name = "roll", .group = kCameraGroup,
                                             .help = "degrees the picture turns counter-clockwise about its centre",
                                             .expected = "a finite angle in degrees"}),
    ss::fields::field<&CameraOptions::fill>({.name = "fill", .group = kMeshGroup,
                                             .help = "how large the mesh is framed: its bounding sphere's image radius over half the smaller side",
                                             .expected = "a fraction in (0, 1]",
                                             .range = {.min = 0, .max = 1, .min_open = true}}),
};

inline constexpr std::span<const ss::fields::Field<CameraOptions>> camera_fields() { return kCameraFields; }

}  // namespace ss::render
