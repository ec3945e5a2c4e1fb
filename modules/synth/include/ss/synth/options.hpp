// Options and result of the Style Spheres synthesis (Roy & Humphreys, sections 3.2 to 3.4).
// Defaults are the coherent mode (synth README, "Beyond the paper"); preset("paper") gives the
// paper's settings (search targeted, window 5). Every field is listed once in option_fields()
// (src/options.cpp): the CLI flags of analogy_render, its --stats JSON, the Python attributes of
// stylespheres.SynthOptions, check()'s ranges and the docs' option tables all read that list.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "ss/core/fields.hpp"

namespace ss::synth {

// The initial output image: the lit-sphere (environment-map) image as in the paper, or seeded
// noise as in Wei and Levoy.
enum class Init { Envmap, Noise };

// targeted: the paper's search, a small window around the atlas pixel at each pixel's normal.
// envmap:   no synthesis; the output is the lit-sphere image (Lit Sphere / MatCap).
// full-flann, full-exact: full-image Image Analogies (ss::analogy), for comparison.
// coherent: beyond the paper (synth README, "Beyond the paper"): the finished-half neighbourhood,
//           a tone guide and Ashikhmin coherence candidates added to the targeted window.
enum class Search { Targeted, Envmap, FullFlann, FullExact, Coherent };

enum class Weighting { Gaussian, Uniform };
enum class Feature { Luminance, Rgb };
// scanline: row by row; random: a seeded permutation; interval: every `interval`-th pixel of
// every `interval`-th row, then the next offsets, until all are visited.
enum class Order { Scanline, Random, Interval };
// Inner contours (ss/core/inner_band.hpp): off, on, or auto, drawn where the atlas's rim carries
// ink (an outline or a dark band just outside it, ss/core/rim_ink.hpp) and not where it meets bare
// paper, whose copy would cut a light gap into the farther part (synth README, "Inner contours").
enum class InnerContours { Off, On, Auto };

struct Options {
  Init init = Init::Envmap;
  Search search = Search::Coherent;  // the default mode; preset("paper") is Targeted
  int window = 3;           // search window in atlas pixels (odd, >= 1); the paper's is 5
  int patch = 5;            // neighbourhood compared, output pixels (odd, >= 1)
  Weighting weighting = Weighting::Gaussian;
  double sigma = 1.0;       // Gaussian sigma in px for the neighbourhood weights (see synth README)
  Feature feature = Feature::Luminance;
  Order order = Order::Scanline;
  int interval = 4;         // step of the interval order
  int passes = 1;           // sweeps over the object
  bool silhouette = true;   // the separate silhouette pass over the band
  int band = 10;            // silhouette band, px outside the object
  double inset = 0.97;      // normal-to-atlas scale so that silhouettes land just inside the rim
  std::uint64_t seed = 0;   // for noise init and random order
  int threads = 1;          // 0 = all cores; the output is the same at any count
  // Inner contours (ss/core/inner_band.hpp): the far side of an occlusion inside the object is
  // drawn in the silhouette pass like the band outside it (needs the G-buffer's depth); auto: where
  // the atlas's rim carries ink (draws_inner_contours, ss/synth/synth.hpp).
  InnerContours inner_contours = InnerContours::Auto;
  double inner_depth = 3.0;     // px: a step in depth beyond both sides' extrapolations that is an occlusion
  int inner_band = 4;           // px on the far side drawn from the rim
  double inner_crease_deg = 0.0;  // also creases, where neighbouring normals turn by more than this; 0 = off
  // search = coherent only (see the synth README, "Beyond the paper"):
  double tone_weight = 0.3;      // weight of the squared tone-guide difference (luminance^2 units)
  double tone_sigma = 8.0;       // px, blur of the atlas luminance that makes the tone guide
  double position_weight = 0.0;  // weight of the squared distance (atlas px) to the normal's pixel
  bool coherence = true;         // add Ashikhmin candidates continuing finished neighbours' sources
  double coherence_factor = 0.65; // multiplies a coherence candidate's score (< 1 favours continuing)
  double tone_feedback = 2.0;    // weight of the squared difference between the finished output's
                                 // local mean (with the candidate) and the atlas tone at q
  int feedback_radius = 3;       // px, half size of the box that local mean covers
  double feedback_sigma = 1.0;   // px, blur of the atlas luminance that the local mean is held to
  double tone_inset = 1.0;       // the target's tone is read at normal_to_pixel(n, tone_inset): 1 = where
                                 // the normal lies on the drawn sphere (`inset` keeps the window off the rim)
  double tone_balance = 2.5;     // share of the feedback box's mean tone error (the copies' guide tone
                                 // against their targets') taken off the next pixel's target; 0 = off
  double rim_anchor = 8.0;       // px: object pixels this near the object's edge take their window as far
                                 // inside the atlas rim as they are inside the edge (1 atlas px per px),
                                 // where that lies further out than c_q; 0 = off (synth README)
  double band_guide = 3e4;       // weight of the squared difference (px^2) between a band candidate's
                                 // distance outside the atlas disc and the band pixel's outside the
                                 // object, added to the silhouette pass's sums; 0 = the paper's pass
  double tone_shift = 0.0;       // fraction of the tone-guide difference tau_q - G(k) added to the
                                 // copied colour (0: exact copies; 1: the chunk takes q's tone)
  double shift_speed = 1.5;      // where c_q moves faster than this (atlas px per output px, the larger
                                 // singular value of d c_q / d(x, y)), the tone shift rises from
                                 // tone_shift to 1 over `shift_speed_span`; 0 = off (synth README)
  double shift_speed_span = 1.0; // atlas px per px over which that shift rises to 1 (> 0)
  // Sequences (synthesize_frame with the previous frame's history; search = coherent; see the synth
  // README, "Sequences"). Without a history these fields change nothing:
  bool temporal = true;          // keep the sources carried from the previous frame (off: independent frames)
  double temporal_factor = 0.25; // multiplies the carried candidate's score (< 1 favours keeping it)
  double temporal_weight = 0.0;  // weight of the squared difference between a candidate's luminance and
                                 // the previous frame's output warped to the pixel (object pixels)
  double temporal_band_weight = 1.0; // the same for a silhouette-band pixel, held to the previous frame's
                                 // luminance only where that copied the band at its distance (synth README)
  double temporal_drift = 12.0;  // atlas px: a carried source further than this from the window centre
                                 // is not offered (the normal has turned too far under it)

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// The registry of Options' fields, in declaration order (ss/core/fields.hpp). Groups: kSearchGroup
// (the style and search, every mode), kCoherentGroup (search = coherent only) and kTemporalGroup
// (sequences only).
inline constexpr std::string_view kSearchGroup = "style and search";
inline constexpr std::string_view kCoherentGroup = "coherent-mode tuning";
inline constexpr std::string_view kTemporalGroup = "sequences";
std::span<const ss::fields::Field<Options>> option_fields();

// What a run produced, for the output file, --dump and --stats.
struct Result {
  cv::Mat rgb;       // CV_8UC3 output; background pixels hold the atlas's paper colour
  cv::Mat initial;   // CV_8UC3 the initial image the search started from; empty unless asked for
                     // (ss/synth/synth.hpp ResultImages, asked for by default)
  cv::Mat source;    // CV_32SC2 atlas pixel (x, y) each output pixel was copied from; (-1, -1) where none
  cv::Mat coverage;  // CV_8UC1 255 where the output was drawn (object and, with silhouette on, band)
  cv::Mat position;  // CV_32FC2 synthesize_frame only: the sub-pixel atlas point each copy stands for
                     // (source plus the offset a kept copy carries, |offset| <= 0.5); (-1, -1) where none
  cv::Mat anchor;    // CV_32FC2 synthesize_frame only: the window centre c_q, atlas px, where and when each
                     // copy was made (kept copies carry theirs); (-1, -1) where none
  double init_ms = 0;
  double synthesis_ms = 0;
  double silhouette_ms = 0;
  std::int64_t object_pixels = 0;
  std::int64_t band_pixels = 0;
  std::int64_t kept_pixels = 0;  // synthesize_frame: drawn pixels that kept the source carried from the history
};

// Named settings: "coherent" = Options{} (the default mode, synth README "Beyond the paper");
// "paper" = the paper's targeted search as published (search targeted, window 5, the other fields
// as Options{}; the coherent-only fields are unused). Throws std::invalid_argument for other names.
Options preset(std::string_view name);

// Names used by the CLI, JSON stats and Python ("envmap", "full-flann", ...).
std::string_view to_string(Init v);
std::string_view to_string(Search v);
std::string_view to_string(Weighting v);
std::string_view to_string(Feature v);
std::string_view to_string(Order v);
// Parse a name; throw std::invalid_argument naming `field` and listing the accepted names.
Init parse_init(std::string_view s, std::string_view field = "init");
Search parse_search(std::string_view s, std::string_view field = "search");
Weighting parse_weighting(std::string_view s, std::string_view field = "weighting");
Feature parse_feature(std::string_view s, std::string_view field = "feature");
Order parse_order(std::string_view s, std::string_view field = "order");

}  // namespace ss::synth
