// The output image of a synthesis, with its background: the drawing's own paper (a texture made
// from the atlas's clean paper sample), the flat paper colour, a colour, or transparency.
//
// The band around the model is laid on the background by its ink opacity, so that the band and
// the background are one sheet: a band pixel's colour c against the paper colour P gives the
// opacity a (the least a with c = a k + (1 - a) P for an ink k in [0, 255]^3: per channel
// (P - c) / P where c is darker, (c - P) / (255 - P) where lighter, the largest of the three),
// less the paper's own grain: a' = a * clamp((a - a0) / a0, 0, 1), a0 the 95th percentile of a over
// the paper sample (0.05 without one), so paper grain is 0 and every mark of a >= 2 a0 keeps its
// exact colour over P; then k = P + (c - P) / a' and the pixel is a' k + (1 - a') B over the
// background B. The object is opaque. Transparent output writes a' as alpha (1 on the object, 0
// beyond the band), so the output over P is the drawing, and over white or black it is the
// drawing's marks with no paper around the model.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/fields.hpp"
#include "ss/synth/options.hpp"

namespace ss::synth {

struct Background {
  // paper:       the paper texture (paper_texture) from the atlas's sample, or from a corner of the
  //              atlas beyond its band when it has none (the flat colour when no corner is clean);
  // paper_flat:  the atlas's paper colour;
  // colour:      `colour`;
  // transparent: RGBA with the soft alpha above.
  enum class Kind { Paper, PaperFlat, Colour, Transparent } kind = Kind::Paper;
  cv::Vec3b colour{255, 255, 255};  // RGB, for colour
  std::uint64_t seed = 0;           // the paper texture's
  int bit_depth = 8;                // 8 or 16 bits per channel

  // Throws std::invalid_argument naming the field unless bit_depth is 8 or 16.
  void check() const;
};

// "paper", "paper-flat", "transparent", "color:#rrggbb" (also "colour:"), and the older spellings
// "#rrggbb" and "R,G,B" (0 to 255); throws std::invalid_argument naming `field` otherwise.
Background parse_background(std::string_view s, std::string_view field = "background");
std::string to_string(const Background& b);

// What the output image is written on, as the apps and Python set it: every field is listed once
// in output_fields() (the --background and --bit-depth flags, --stats, ss.OutputOptions and the
// docs' tables read it).
struct OutputOptions {
  std::string background = "paper";  // parse_background's spellings
  int bit_depth = 8;                  // bits per channel: 8, or 16 (PNG)

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// The registry of OutputOptions' fields (ss/core/fields.hpp), in group kOutputGroup.
inline constexpr std::string_view kOutputGroup = "output";
std::span<const ss::fields::Field<OutputOptions>> output_fields();

// The Background of checked options, its paper texture seeded by `seed` (the synthesis's).
Background background_of(const OutputOptions& o, std::uint64_t seed);

// The output of `res` (Result of synthesize) on the background: CV_8UC3 or CV_16UC3, CV_8UC4 or
// CV_16UC4 for transparent. res.coverage says which pixels were drawn; object pixels are those of
// `object` (CV_8UC1, the G-buffer's mask). The rows in bands on `threads` threads, the calling one
// among them (0 = all cores, 1 = the calling thread alone; the same bytes at any count).
cv::Mat compose(const Result& res, const cv::Mat& object, const StyleAtlas& atlas, const Background& background,
                int threads = 1);

// The sheet compose() lays an image of `size` on (CV_8UC3; empty for transparent): the paper
// texture, or a flat colour. It depends only on the atlas, the background and the size, so a
// sequence or a server drawing many images of one size makes it once and passes it to the
// overload below (the paper texture is most of compose()'s time).
cv::Mat background_sheet(const StyleAtlas& atlas, const Background& background, cv::Size size);
cv::Mat compose(const Result& res, const cv::Mat& object, const StyleAtlas& atlas, const Background& background,
                const cv::Mat& sheet, int threads = 1);

// A stationary texture of `size` with the sample's colour statistics (CV_8UC3 RGB): the sample's
// mean plus its deviation, windowed at its border, convolved with one seeded field of white noise
// for all three channels (random-phase spot noise, Galerne, Gousseau and Morel 2011), so it has
// the sample's spectrum and colour correlations and no period within the image: no visible repeats.
// Made by real transforms in single precision over uniform noise (an 800 px square: 37 ms of CPU
// at load 5, synth_bench BM_PaperSheet).
cv::Mat paper_texture(const cv::Mat& sample, cv::Size size, std::uint64_t seed);

// The paper sample compose() uses: the atlas's, else the cleanest corner square beyond its band
// (empty when none is clean).
cv::Mat paper_sample(const StyleAtlas& atlas);

// The ink opacity a' of colour c over paper p with grain floor a0 (see the top), in [0, 1].
double ink_opacity(const cv::Vec3d& c, const cv::Vec3d& paper, double floor);

}  // namespace ss::synth
