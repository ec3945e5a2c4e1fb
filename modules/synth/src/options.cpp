#include "ss/synth/options.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "ss/core/check.hpp"

namespace ss::synth {

namespace {

template <class E, std::size_t N>
using Names = std::array<std::pair<E, std::string_view>, N>;

constexpr Names<Init, 2> kInit{{{Init::Envmap, "envmap"}, {Init::Noise, "noise"}}};
constexpr Names<Search, 5> kSearch{{{Search::Targeted, "targeted"},
                                    {Search::Envmap, "envmap"},
                                    {Search::FullFlann, "full-flann"},
                                    {Search::FullExact, "full-exact"},
                                    {Search::Coherent, "coherent"}}};
constexpr Names<Weighting, 2> kWeighting{{{Weighting::Gaussian, "gaussian"}, {Weighting::Uniform, "uniform"}}};
constexpr Names<Feature, 2> kFeature{{{Feature::Luminance, "luminance"}, {Feature::Rgb, "rgb"}}};
constexpr Names<Order, 3> kOrder{{{Order::Scanline, "scanline"}, {Order::Random, "random"}, {Order::Interval, "interval"}}};

template <class E, std::size_t N>
std::string_view name_of(const Names<E, N>& names, E v) {
  for (const auto& [e, n] : names) {
    if (e == v) return n;
  }
  return "unknown";
}

template <class E, std::size_t N>
E parse(const Names<E, N>& names, std::string_view s, std::string_view field) {
  std::string accepted;
  for (const auto& [e, n] : names) {
    if (n == s) return e;
    if (!accepted.empty()) accepted += " | ";
    accepted += n;
  }
  fail_arg(field, to_display(s), "one of " + accepted);
}

}  // namespace

std::string_view to_string(Init v) { return name_of(kInit, v); }
std::string_view to_string(Search v) { return name_of(kSearch, v); }
std::string_view to_string(Weighting v) { return name_of(kWeighting, v); }
std::string_view to_string(Feature v) { return name_of(kFeature, v); }
std::string_view to_string(Order v) { return name_of(kOrder, v); }

Init parse_init(std::string_view s, std::string_view field) { return parse(kInit, s, field); }
Search parse_search(std::string_view s, std::string_view field) { return parse(kSearch, s, field); }
Weighting parse_weighting(std::string_view s, std::string_view field) { return parse(kWeighting, s, field); }
Feature parse_feature(std::string_view s, std::string_view field) { return parse(kFeature, s, field); }
Order parse_order(std::string_view s, std::string_view field) { return parse(kOrder, s, field); }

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
  auto odd_size = [](int v) { return v >= 1 && v <= 31 && v % 2 == 1; };
  check_arg(odd_size(window), "window", window, "an odd number from 1 to 31");
  check_arg(odd_size(patch), "patch", patch, "an odd number from 1 to 31");
  check_arg(std::isfinite(sigma) && sigma > 0.0 && sigma <= 100.0, "sigma", sigma, "a Gaussian sigma in (0, 100] px");
  check_arg(interval >= 1 && interval <= 64, "interval", interval, "a step from 1 to 64");
  check_arg(passes >= 1 && passes <= 100, "passes", passes, "1 to 100 sweeps");
  check_arg(band >= 0 && band <= 256, "band", band, "0 to 256 px");
  check_arg(std::isfinite(inset) && inset > 0.0 && inset <= 1.0, "inset", inset, "a factor in (0, 1]");
  check_arg(threads >= 0 && threads <= 1024, "threads", threads, "0 (all cores) to 1024");
  check_arg(name_of(kInit, init) != "unknown", "init", static_cast<int>(init), "envmap | noise");
  check_arg(name_of(kSearch, search) != "unknown", "search", static_cast<int>(search), "targeted | envmap | full-flann | full-exact | coherent");
  check_arg(std::isfinite(tone_weight) && tone_weight >= 0.0 && tone_weight <= 1e6, "tone_weight", tone_weight, "a weight in [0, 1e6]");
  check_arg(std::isfinite(tone_sigma) && tone_sigma > 0.0 && tone_sigma <= 100.0, "tone_sigma", tone_sigma, "a Gaussian sigma in (0, 100] px");
  check_arg(std::isfinite(position_weight) && position_weight >= 0.0 && position_weight <= 1e6, "position_weight", position_weight, "a weight in [0, 1e6]");
  check_arg(std::isfinite(coherence_factor) && coherence_factor > 0.0 && coherence_factor <= 1.0, "coherence_factor", coherence_factor, "a factor in (0, 1]");
  check_arg(std::isfinite(tone_feedback) && tone_feedback >= 0.0 && tone_feedback <= 1e6, "tone_feedback", tone_feedback, "a weight in [0, 1e6]");
  check_arg(std::isfinite(feedback_sigma) && feedback_sigma > 0.0 && feedback_sigma <= 100.0, "feedback_sigma", feedback_sigma, "a Gaussian sigma in (0, 100] px");
  check_arg(std::isfinite(tone_shift) && tone_shift >= 0.0 && tone_shift <= 1.0, "tone_shift", tone_shift, "a fraction in [0, 1]");
  check_arg(std::isfinite(shift_speed) && shift_speed >= 0.0 && shift_speed <= 1e6, "shift_speed", shift_speed, "a speed in [0, 1e6] atlas px per px (0 = off)");
  check_arg(std::isfinite(shift_speed_span) && shift_speed_span > 0.0 && shift_speed_span <= 1e6, "shift_speed_span", shift_speed_span, "a span in (0, 1e6] atlas px per px");
  check_arg(std::isfinite(tone_inset) && tone_inset > 0.0 && tone_inset <= 1.0, "tone_inset", tone_inset, "a scale in (0, 1]");
  check_arg(std::isfinite(tone_balance) && tone_balance >= 0.0 && tone_balance <= 10.0, "tone_balance", tone_balance, "a share in [0, 10] (0 = off)");
  check_arg(std::isfinite(rim_anchor) && rim_anchor >= 0.0 && rim_anchor <= 16.0, "rim_anchor", rim_anchor, "a distance in [0, 16] px (0 = off)");
  check_arg(std::isfinite(band_guide) && band_guide >= 0.0 && band_guide <= 1e9, "band_guide", band_guide, "a weight in [0, 1e9] (0 = off)");
  check_arg(feedback_radius >= 1 && feedback_radius <= 64, "feedback_radius", feedback_radius, "1 to 64 px");
  if (search == Search::Coherent) {
    // The coherent sweep is scan-line, luminance, from the finished half: refuse what it would ignore.
    check_arg(order == Order::Scanline, "order", to_string(order), "scanline for search coherent (preset paper has the others)");
    check_arg(feature == Feature::Luminance, "feature", to_string(feature), "luminance for search coherent (preset paper has rgb)");
    check_arg(init == Init::Envmap, "init", to_string(init), "envmap for search coherent (preset paper has noise)");
  }
  check_arg(name_of(kWeighting, weighting) != "unknown", "weighting", static_cast<int>(weighting), "gaussian | uniform");
  check_arg(name_of(kFeature, feature) != "unknown", "feature", static_cast<int>(feature), "luminance | rgb");
  check_arg(name_of(kOrder, order) != "unknown", "order", static_cast<int>(order), "scanline | random | interval");
}

}  // namespace ss::synth
