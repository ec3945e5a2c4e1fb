// The studio's limits: how many sessions, how long they live, how large an upload or a render may
// be. Declared once in kLimitFields: the command line's flags, check() and the page's /api/info
// read that list. The working folder holds at most `sessions` session folders, each with one
// drawing, one mesh and one export at a time, so it stays under
// sessions * (drawing_mib + mesh_mib + an export: a PNG of max_side^2 pixels, or a turntable's MP4).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "ss/core/fields.hpp"

namespace ss::studio {

struct Limits {
  int sessions = 16;             // open at once (one per tab); a further tab is refused with 503
  double idle_minutes = 30;      // a session unused this long is closed and its folder removed
  int drawing_mib = 32;          // largest drawing upload, MiB
  double drawing_megapixels = 40;  // largest drawing, refused from its header before decoding
  int mesh_mib = 64;             // largest mesh upload, MiB
  int max_side = 2048;           // largest width or height a render or export may ask for, px
  int preview_size = 400;        // the longer side of the previews drawn while orbiting, px
  int compare_size = 256;        // the side of the comparison panels, px
  int workers = 0;               // syntheses run at once, 0 = the number of cores
  int turntable_frames = 360;    // most frames a turntable export may ask for

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

inline constexpr std::string_view kLimitsGroup = "limits";

inline constexpr std::array kLimitFields{
    ss::fields::field<&Limits::sessions>({.name = "sessions", .group = kLimitsGroup,
                                          .help = "sessions open at once (one per tab)",
                                          .expected = "1 to 256", .range = {.min = 1, .max = 256}}),
    ss::fields::field<&Limits::idle_minutes>({.name = "idle_minutes", .group = kLimitsGroup,
                                              .help = "minutes after which an unused session is closed",
                                              .expected = "minutes in (0, 1440]",
                                              .range = {.min = 0, .max = 1440, .min_open = true}}),
    ss::fields::field<&Limits::drawing_mib>({.name = "drawing_mib", .group = kLimitsGroup,
                                             .help = "largest drawing upload, MiB",
                                             .expected = "1 to 1024 MiB", .range = {.min = 1, .max = 1024}}),
    ss::fields::field<&Limits::drawing_megapixels>({.name = "drawing_megapixels", .group = kLimitsGroup,
                                                    .help = "largest drawing, megapixels (read from its header)",
                                                    .expected = "megapixels in (0, 100]",
                                                    .range = {.min = 0, .max = 100, .min_open = true}}),
    ss::fields::field<&Limits::mesh_mib>({.name = "mesh_mib", .group = kLimitsGroup,
                                          .help = "largest mesh upload, MiB",
                                          .expected = "1 to 1024 MiB", .range = {.min = 1, .max = 1024}}),
    ss::fields::field<&Limits::max_side>({.name = "max_side", .group = kLimitsGroup,
                                          .help = "largest width or height of a render or export, px",
                                          .expected = "16 to 8192 px", .range = {.min = 16, .max = 8192}}),
    ss::fields::field<&Limits::preview_size>({.name = "preview_size", .group = kLimitsGroup,
                                              .help = "longer side of the previews drawn while orbiting, px",
                                              .expected = "16 to 2048 px", .range = {.min = 16, .max = 2048}}),
    ss::fields::field<&Limits::compare_size>({.name = "compare_size", .group = kLimitsGroup,
                                              .help = "side of the comparison panels, px",
                                              .expected = "32 to 1024 px", .range = {.min = 32, .max = 1024}}),
    ss::fields::field<&Limits::workers>({.name = "workers", .group = kLimitsGroup,
                                         .help = "syntheses run at once, 0 = the number of cores",
                                         .expected = "0 (the cores) to 64", .range = {.min = 0, .max = 64}}),
    ss::fields::field<&Limits::turntable_frames>({.name = "turntable_frames", .group = kLimitsGroup,
                                                  .help = "most frames a turntable export may ask for",
                                                  .expected = "1 to 3600", .range = {.min = 1, .max = 3600}}),
};

inline constexpr std::span<const ss::fields::Field<Limits>> limit_fields() { return kLimitFields; }

inline void Limits::check() const { ss::fields::check(limit_fields(), *this); }

}  // namespace ss::studio
