#include "ss/synth/options.hpp"

#include <array>
#include <string>

#include "ss/core/check.hpp"

namespace ss::synth {

namespace {

using ss::fields::field;

// Names of the enums' values, indexed by the value (the registry's choices).
constexpr std::array<std::string_view, 2> kInit{"envmap", "noise"};
constexpr std::array<std::string_view, 5> kSearch{"targeted", "envmap", "full-flann", "full-exact", "coherent"};
constexpr std::array<std::string_view, 2> kWeighting{"gaussian", "uniform"};
constexpr std::array<std::string_view, 2> kFeature{"luminance", "rgb"};
constexpr std::array<std::string_view, 3> kOrder{"scanline", "random", "interval"};
constexpr std::array<std::string_view, 2> kOnOff{"off", "on"};
constexpr std::array<std::string_view, 3> kInnerContours{"off", "on", "auto"};

constexpr std::string_view S = kSearchGroup, C = kCoherentGroup, T = kTemporalGroup;

constexpr std::array kFields{
    field<&Options::init>({.name = "init", .group = S,
                           .help = "the initial image: envmap (the lit sphere, as the paper) or noise (Wei and Levoy)",
                           .choices = kInit}),
    field<&Options::search>({.name = "search", .group = S,
                             .help = "coherent (the default mode), targeted (the paper's), envmap (the lit sphere "
                                     "alone), full-flann | full-exact (Image Analogies)",
                             .choices = kSearch}),
    field<&Options::window>({.name = "window", .group = S, .help = "search window, atlas px (the paper's is 5)",
                             .expected = "an odd number from 1 to 31", .range = {.min = 1, .max = 31, .odd = true}}),
    field<&Options::patch>({.name = "patch", .group = S, .help = "neighbourhood compared, output px",
                            .expected = "an odd number from 1 to 31", .range = {.min = 1, .max = 31, .odd = true}}),
    field<&Options::weighting>({.name = "weighting", .group = S, .help = "weights over the neighbourhood",
                                .choices = kWeighting}),
    field<&Options::sigma>({.name = "sigma", .group = S, .help = "Gaussian sigma of the neighbourhood weights, px",
                            .expected = "a Gaussian sigma in (0, 100] px",
                            .range = {.min = 0, .max = 100, .min_open = true}}),
    field<&Options::feature>({.name = "feature", .group = S, .help = "what the neighbourhoods compare",
                              .choices = kFeature}),
    field<&Options::order>({.name = "order", .group = S,
                            .help = "pixel order: row by row, a seeded permutation, or every interval-th pixel first",
                            .choices = kOrder}),
    field<&Options::interval>({.name = "interval", .group = S, .help = "step of the interval order",
                               .expected = "a step from 1 to 64", .range = {.min = 1, .max = 64}}),
    field<&Options::passes>({.name = "passes", .group = S, .help = "sweeps over the object",
                             .expected = "1 to 100 sweeps", .range = {.min = 1, .max = 100}}),
    field<&Options::silhouette>({.name = "silhouette", .group = S, .help = "the separate silhouette pass over the band",
                                 .choices = kOnOff}),
    field<&Options::band>({.name = "band", .group = S, .help = "silhouette band, px outside the object",
                           .expected = "0 to 256 px", .range = {.min = 0, .max = 256}}),
    field<&Options::inset>({.name = "inset", .group = S,
                            .help = "normal-to-atlas scale, so that silhouettes land just inside the rim",
                            .expected = "a factor in (0, 1]", .range = {.min = 0, .max = 1, .min_open = true}}),
    field<&Options::seed>({.name = "seed", .group = S, .help = "seed of the noise init and the random order",
                           .expected = "a whole number, 0 or more"}),
    field<&Options::threads>({.name = "threads", .group = S,
                              .help = "threads, 0 = all cores: every part runs on at most this many at once (1: the calling thread alone); the same output at any count",
                              .expected = "0 (all cores) to 1024", .range = {.min = 0, .max = 1024}}),
    field<&Options::inner_contours>({.name = "inner_contours", .group = S,
                                     .help = "draw the far side of an occlusion inside the object like the silhouette "
                                             "band (meshes and analytic targets: needs depth); auto: where the "
                                             "style's rim carries ink, not where it meets bare paper",
                                     .choices = kInnerContours}),
    field<&Options::inner_depth>({.name = "inner_depth", .group = S,
                                  .help = "depth step, px, beyond both sides' extrapolations that makes an occlusion",
                                  .expected = "a step in (0, 1e6] px", .range = {.min = 0, .max = 1e6, .min_open = true}}),
    field<&Options::inner_band>({.name = "inner_band", .group = S, .help = "px on an occlusion's far side drawn from the rim",
                                 .expected = "1 to 64 px", .range = {.min = 1, .max = 64}}),
    field<&Options::inner_crease_deg>({.name = "inner_crease_deg", .group = S,
                                       .help = "inner contours along creases too, where neighbouring normals turn by "
                                               "more than this, degrees",
                                       .expected = "an angle in [0, 180) degrees (0 = off)",
                                       .range = {.min = 0, .max = 180, .max_open = true}}),
    field<&Options::tone_weight>({.name = "tone_weight", .group = C, .help = "weight of the tone guide",
                                  .expected = "a weight in [0, 1e6]", .range = {.min = 0, .max = 1e6}}),
    field<&Options::tone_sigma>({.name = "tone_sigma", .group = C,
                                 .help = "blur of the atlas luminance that makes the tone guide, atlas px",
                                 .expected = "a Gaussian sigma in (0, 100] px",
                                 .range = {.min = 0, .max = 100, .min_open = true}}),
    field<&Options::position_weight>({.name = "position_weight", .group = C,
                                      .help = "weight of the squared distance to the normal's atlas pixel",
                                      .expected = "a weight in [0, 1e6]", .range = {.min = 0, .max = 1e6}}),
    field<&Options::coherence>({.name = "coherence", .group = C,
                                .help = "Ashikhmin candidates continuing the finished neighbours' sources",
                                .choices = kOnOff}),
    field<&Options::coherence_factor>({.name = "coherence_factor", .group = C,
                                       .help = "factor on a coherence candidate's score (< 1 favours continuing)",
                                       .expected = "a factor in (0, 1]",
                                       .range = {.min = 0, .max = 1, .min_open = true}}),
    field<&Options::tone_feedback>({.name = "tone_feedback", .group = C,
                                    .help = "weight holding the output's local mean to the atlas tone",
                                    .expected = "a weight in [0, 1e6]", .range = {.min = 0, .max = 1e6}}),
    field<&Options::feedback_radius>({.name = "feedback_radius", .group = C,
                                      .help = "half size of that local mean's box, px", .expected = "1 to 64 px",
                                      .range = {.min = 1, .max = 64}}),
    field<&Options::feedback_sigma>({.name = "feedback_sigma", .group = C,
                                     .help = "blur of the tone that the local mean is held to, atlas px",
                                     .expected = "a Gaussian sigma in (0, 100] px",
                                     .range = {.min = 0, .max = 100, .min_open = true}}),
    field<&Options::tone_inset>({.name = "tone_inset", .group = C,
                                 .help = "normal-to-atlas scale at which the target's tone is read",
                                 .expected = "a scale in (0, 1]", .range = {.min = 0, .max = 1, .min_open = true}}),
    field<&Options::tone_balance>({.name = "tone_balance", .group = C,
                                   .help = "share of the finished box's mean tone error taken off the next target",
                                   .expected = "a share in [0, 10] (0 = off)", .range = {.min = 0, .max = 10}}),
    field<&Options::rim_anchor>({.name = "rim_anchor", .group = C,
                                 .help = "px from the object's edge over which the window moves out to the atlas rim",
                                 .expected = "a distance in [0, 16] px (0 = off)", .range = {.min = 0, .max = 16}}),
    field<&Options::band_guide>({.name = "band_guide", .group = C,
                                 .help = "weight holding the outline band's copies to their distance outside the "
                                         "silhouette",
                                 .expected = "a weight in [0, 1e9] (0 = off)", .range = {.min = 0, .max = 1e9}}),
    field<&Options::tone_shift>({.name = "tone_shift", .group = C,
                                 .help = "fraction of the tone difference added to the copies",
                                 .expected = "a fraction in [0, 1]", .range = {.min = 0, .max = 1}}),
    field<&Options::shift_speed>({.name = "shift_speed", .group = C,
                                  .help = "atlas px per px above which copies take the target's tone",
                                  .expected = "a speed in [0, 1e6] atlas px per px (0 = off)",
                                  .range = {.min = 0, .max = 1e6}}),
    field<&Options::shift_speed_span>({.name = "shift_speed_span", .group = C,
                                       .help = "speed over which that tone shift rises to 1",
                                       .expected = "a span in (0, 1e6] atlas px per px",
                                       .range = {.min = 0, .max = 1e6, .min_open = true}}),
    field<&Options::temporal>({.name = "temporal", .group = T,
                               .help = "keep the sources carried along the motion from the previous frame (off: "
                                       "independent frames)",
                               .choices = kOnOff}),
    field<&Options::temporal_factor>({.name = "temporal_factor", .group = T,
                                      .help = "factor on the carried candidate's score (< 1 favours keeping it)",
                                      .expected = "a factor in (0, 1]",
                                      .range = {.min = 0, .max = 1, .min_open = true}}),
    field<&Options::temporal_weight>({.name = "temporal_weight", .group = T,
                                      .help = "weight holding each copy to the previous frame's output warped to it",
                                      .expected = "a weight in [0, 1e6]", .range = {.min = 0, .max = 1e6}}),
    field<&Options::temporal_band_weight>({.name = "temporal_band_weight", .group = T,
                                           .help = "weight holding each band copy to the previous frame's band at its distance",
                                           .expected = "a weight in [0, 1e6]", .range = {.min = 0, .max = 1e6}}),
    field<&Options::temporal_drift>({.name = "temporal_drift", .group = T,
                                     .help = "atlas px a carried source may lie from the window centre",
                                     .expected = "a distance in [0, 1e4] atlas px", .range = {.min = 0, .max = 1e4}}),
};

template <std::size_t N, class E>
std::string_view name_of(const std::array<std::string_view, N>& names, E v) {
  const auto i = static_cast<std::size_t>(v);
  return i < N ? names[i] : std::string_view("unknown");
}

template <class E, std::size_t N>
E parse(const std::array<std::string_view, N>& names, std::string_view s, std::string_view field) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == s) return static_cast<E>(i);
  }
  fail_arg(field, to_display(s), ss::fields::type_words(ss::fields::Kind::Choice, names));
}

}  // namespace

std::span<const ss::fields::Field<Options>> option_fields() { return kFields; }

std::string_view to_string(Init v) { return name_of(kInit, v); }
std::string_view to_string(Search v) { return name_of(kSearch, v); }
std::string_view to_string(Weighting v) { return name_of(kWeighting, v); }
std::string_view to_string(Feature v) { return name_of(kFeature, v); }
std::string_view to_string(Order v) { return name_of(kOrder, v); }

Init parse_init(std::string_view s, std::string_view field) { return parse<Init>(kInit, s, field); }
Search parse_search(std::string_view s, std::string_view field) { return parse<Search>(kSearch, s, field); }
Weighting parse_weighting(std::string_view s, std::string_view field) { return parse<Weighting>(kWeighting, s, field); }
Feature parse_feature(std::string_view s, std::string_view field) { return parse<Feature>(kFeature, s, field); }
Order parse_order(std::string_view s, std::string_view field) { return parse<Order>(kOrder, s, field); }

Options preset(std::string_view name) {
  Options o;
  if (name == "coherent") return o;
  if (name == "paper") {
    o.search = Search::Targeted;
    o.window = 5;
    return o;
  }
  fail_arg("preset", to_display(name), "paper | coherent");
}

void Options::check() const {
  ss::fields::check(option_fields(), *this);  // every field's range, in declaration order
  if (search == Search::Coherent) {
    // The coherent sweep is scan-line, luminance, from the finished half: refuse what it would ignore.
    check_arg(order == Order::Scanline, "order", to_string(order), "scanline for search coherent (preset paper has the others)");
    check_arg(feature == Feature::Luminance, "feature", to_string(feature), "luminance for search coherent (preset paper has rgb)");
    check_arg(init == Init::Envmap, "init", to_string(init), "envmap for search coherent (preset paper has noise)");
  }
}

}  // namespace ss::synth
