// Full-image Image Analogies (Hertzmann, Jacobs, Oliver, Curless, Salesin 2001) in the Style
// Spheres setting, the method the paper compares itself with ("three hours against eleven
// seconds"):
//   A  = the sphere's normal map, built from the atlas (background beyond the rim = (0, 0, 0)),
//   A' = the atlas,  B = the target's normal map (background (0, 0, 0)),  B' = the output.
// Because the background is part of both normal maps, the silhouette band is drawn by the same
// matching, with no separate pass.
//
// Per level, coarsest first, B' is synthesised in scanline order. Each pixel's feature vector
// holds the guide (A/B) over the fine patch x patch neighbourhood, the already synthesised half of
// the A'/B' neighbourhood (luminance or RGB), and the coarser level's coarse_patch x coarse_patch
// of both, every entry weighted by a Gaussian over its neighbourhood. The best approximate match
// over all of A (FLANN randomized kd-trees, or exact brute force) competes with Ashikhmin's
// coherent candidate under Hertzmann's kappa rule; the winner's colour is copied.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/analogy/options.hpp"
#include "ss/analogy/progress.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"

namespace ss::analogy {

// What happened at one pyramid level.
struct LevelStats {
  cv::Size a_size, b_size;
  std::int64_t queries = 0;        // B pixels synthesised
  std::int64_t coherent = 0;       // of which took Ashikhmin's coherent candidate
  double index_ms = 0;             // features of A and, for FLANN, the kd-trees
  double search_ms = 0;
  double coherent_share() const { return queries ? double(coherent) / double(queries) : 0.0; }
};

struct Stats {
  std::vector<LevelStats> levels;  // [0] = finest
  int feature_dims = 0;            // length of the finest level's feature vector
  cv::Mat coarsest;                // CV_8UC3: the coarsest level's B' scaled up to B's size (nearest)
};

// The generic analogy A : A' :: B : B'. Guides are float images with the same 1 to 4 channels
// (normals, or luminance in [0, 1]); A' is CV_8UC3 RGB of A's size.
struct Problem {
  cv::Mat a;          // CV_32FC(k)
  cv::Mat a_prime;    // CV_8UC3
  cv::Mat b;          // CV_32FC(k)
  cv::Mat b_mask;     // CV_8UC1, non-zero = synthesise; empty = every pixel
  cv::Vec3b fill{255, 255, 255};  // B' outside b_mask, and A'/B' beyond the image border
  // Luminance remapping (Options::remap_luminance): the target statistics are those of
  // b_luminance over b_mask when given (CV_32FC1 in [0, 1], B's size), else of the guide b (which
  // must then be single-channel, and A's guide is remapped as well, as in Hertzmann). A' is
  // measured over a_stats_mask (CV_8UC1, A's size; empty = all of A).
  cv::Mat b_luminance;
  cv::Mat a_stats_mask;
};

struct Output {
  cv::Mat rgb;       // CV_8UC3, B's size: A' colours at `source`, `fill` outside b_mask
  cv::Mat source;    // CV_32SC2 A pixel copied; (-1, -1) outside b_mask
  double index_ms = 0, search_ms = 0;
  Stats stats;
};

// Uses from `so`: search (FullFlann or FullExact), patch, weighting, sigma, feature, seed; order
// must be scanline and passes 1 (the coarser-to-finer scanline pass is the algorithm).
// Deterministic: the same inputs and seed give the same bytes (the kd-trees are built from a
// generator seeded from `seed` and the level, see src/deterministic_random_device.hpp).
// Throws std::invalid_argument for bad inputs or options, ss::Cancelled when cancelled.
Output image_analogy(const Problem& problem, const synth::Options& so, const Options& ao,
                     const ProgressFn& progress = {});

// The sphere's normal map A for an atlas: pixel_to_normal(p, inset) inside the disc of radius
// inset * r, (0, 0, 0) beyond it (the drawn rim and the paper, which the silhouette band matches).
cv::Mat sphere_normal_map(const StyleAtlas& atlas, double inset);

// Style Spheres' comparison run: the analogy of the atlas's normal map to the target's. Covers the
// object and, with so.silhouette, the background pixels within so.band px of it. init_ms holds
// the features and indices, synthesis_ms the search, silhouette_ms 0 (the band is part of the
// search). The analogy starts from nothing, so `initial` holds the lit-sphere image, as for the
// targeted search (--dump writes it as envmap.png); the coarsest level's result is in Stats.
// so.threads is not used: each pixel's neighbourhood depends on the pixels before it.
synth::Result synthesize(const StyleAtlas& atlas, const GBuffer& gbuffer, const synth::Options& so,
                         const Options& ao, const ProgressFn& progress = {}, Stats* stats = nullptr);

}  // namespace ss::analogy
