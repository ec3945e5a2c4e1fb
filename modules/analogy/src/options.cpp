#include "ss/analogy/options.hpp"

#include <array>

namespace ss::analogy {

namespace {

using ss::fields::field;

constexpr std::string_view G = kGroup;

constexpr std::array kFields{
    field<&Options::levels>({.name = "levels", .group = G, .help = "Gaussian pyramid levels, the finest included",
                             .expected = "1 to 12", .range = {.min = 1, .max = 12}}),
    field<&Options::kappa>({.name = "kappa", .group = G,
                            .help = "Hertzmann's coherence parameter (0 = the plain best match)",
                            .expected = "a kappa in [0, 1e6]", .range = {.min = 0, .max = 1e6}}),
    field<&Options::coarse_patch>({.name = "coarse_patch", .group = G,
                                   .help = "neighbourhood at the next coarser level, px of that level",
                                   .expected = "an odd number from 1 to 15",
                                   .range = {.min = 1, .max = 15, .odd = true}}),
    field<&Options::flann_trees>({.name = "flann_trees", .group = G, .help = "full-flann: randomized kd-trees",
                                  .expected = "1 to 64", .range = {.min = 1, .max = 64}}),
    field<&Options::flann_checks>({.name = "flann_checks", .group = G, .help = "full-flann: leaves checked per query",
                                   .expected = "1 to 1048576", .range = {.min = 1, .max = 1 << 20}}),
    field<&Options::guide_weight>({.name = "guide_weight", .group = G,
                                   .help = "weight of the normals against the luminance in the feature distance",
                                   .expected = "a weight in (0, 1e6]",
                                   .range = {.min = 0, .max = 1e6, .min_open = true}}),
    field<&Options::remap_luminance>({.name = "remap_luminance", .group = G,
                                      .help = "Hertzmann's luminance remapping of the atlas"}),
};

}  // namespace

std::span<const ss::fields::Field<Options>> option_fields() { return kFields; }

void Options::check() const { ss::fields::check(option_fields(), *this); }

}  // namespace ss::analogy
