// Statistics of a synthesis source map (ss::synth::Result::source: CV_32SC2, the atlas pixel
// (x, y) each output pixel was copied from, (-1, -1) where none). They say how the output was
// put together: long coherent runs or a mosaic of single pixels, how much of the atlas was used,
// and whether the joins between copied pieces show.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"

namespace ss::metrics {

struct SourceStats {
  std::int64_t pixels = 0;      // region pixels with a source
  // Mean length (px) of horizontal runs of coherent copies: a run continues from x to x + 1 while
  // both are in the region and source(x + 1) = source(x) + (1, 0). pixels / runs; NaN if none.
  double mean_run_length = 0;
  // Distinct atlas pixels used, over the atlas domain's pixel count; NaN without a domain.
  double atlas_share = 0;
  // Luminance jumps |y(p) - y(q)| (0..255) between 4-neighbours p, q both in the region with sources:
  // "coherent" pairs have sources that are neighbours in the atlas (Chebyshev distance <= 1, the
  // same pixel included), "seam" pairs have sources further apart.
  std::int64_t coherent_pairs = 0;
  std::int64_t seam_pairs = 0;
  double coherent_jump = 0;     // mean jump over coherent pairs (NaN if none)
  double seam_jump = 0;         // mean jump over seam pairs (NaN if none)
  // seam_jump / coherent_jump: about 1 when the seams do not show, large when they do. NaN unless
  // both kinds of pair exist; +inf when coherent pairs are all flat and seams are not.
  double seam_contrast = 0;
};

// `rgb` is the output image the source map belongs to (CV_8UC3 or CV_32FC3). `atlas_domain`, when
// given, is a CV_8UC1 mask over the atlas (see atlas_domain()); sources outside it still count
// as used pixels only when inside the mask.
SourceStats source_stats(const cv::Mat& source, const cv::Mat& rgb, const cv::Mat& region,
                         const cv::Mat& atlas_domain = cv::Mat());

// The atlas pixels a synthesis can copy from: the disc plus its margin (within radius + margin of
// the centre), clipped to the image. CV_8UC1 of the atlas's size.
cv::Mat atlas_domain(const StyleAtlas& atlas);

// The file form of a source map, as analogy_render --dump writes source.png: a 16-bit RGB PNG with
// R = atlas x, G = atlas y, B = 65535 where the pixel was copied, and (0, 0, 0) where it was not.
// Coordinates up to 65535.
cv::Mat encode_source_map(const cv::Mat& source);  // CV_32SC2 -> CV_16UC3
cv::Mat decode_source_map(const cv::Mat& rgb16);   // CV_16UC3 -> CV_32SC2
void save_source_map(const std::string& path, const cv::Mat& source);
// Refuses (InputError naming the file) images that are not 16-bit RGB or whose B channel is
// neither 0 nor 65535.
cv::Mat load_source_map(const std::string& path);

}  // namespace ss::metrics
