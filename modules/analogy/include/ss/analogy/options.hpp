// Options of the full-image Image Analogies search (Hertzmann et al. 2001), the comparison the
// Style Spheres paper measures itself against. The fields shared with the targeted search
// (patch, weighting, sigma, feature, silhouette, band, inset, seed, and search = full-flann or
// full-exact) come from ss::synth::Options; these are the ones only Image Analogies has. Every
// field is listed once in option_fields() (src/options.cpp): the CLI flags of analogy_render, its
// --stats JSON, the Python attributes of AnalogyOptions and check()'s ranges read that list.
#pragma once

#include <span>
#include <string_view>

#include "ss/core/fields.hpp"

namespace ss::analogy {

struct Options {
  // Gaussian pyramid levels, finest included. 4 suits an 800x800 target and a 256x256 atlas
  // (coarsest 100x100 and 32x32). Every level of both images must be at least `patch` wide.
  int levels = 4;
  // Hertzmann's coherence parameter: the coherent candidate (Ashikhmin's) wins when its distance
  // is at most d_approx * (1 + 2^-l * kappa), l = 0 at the finest level. 0 = plain best match.
  double kappa = 5.0;
  // Neighbourhood at the next coarser level, px of that level (odd). Hertzmann: 3.
  int coarse_patch = 3;
  // FLANN randomized kd-trees (full-flann only): number of trees and leaves checked per query.
  int flann_trees = 4;
  int flann_checks = 64;
  // Weight of the guide channels (A/B: normals in [-1, 1]) relative to the A'/B' channels
  // (luminance or RGB in [0, 1]) in the squared feature distance.
  double guide_weight = 1.0;
  // Hertzmann's luminance remapping: A' luminance (as matched, not as copied) is mapped linearly
  // to the mean and standard deviation of the target's luminance. In the sphere setting the
  // target's luminance is that of its lit-sphere image (the only luminance B has before
  // synthesis); in the generic image analogy it is B's (single-channel) guide, and A is remapped too.
  bool remap_luminance = false;

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// The registry of Options' fields, in declaration order, all in kGroup.
inline constexpr std::string_view kGroup = "full-image analogies";
std::span<const ss::fields::Field<Options>> option_fields();

}  // namespace ss::analogy
