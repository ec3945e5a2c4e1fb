// The coherent search's atlas tables are kept between calls under a key of the atlas and the
// options they read (coherent_atlas.cpp). A key that misses an option the tables read would hand a
// call another option's tables. Every field of the registry is changed in turn, and the tables the
// kept ones give for the changed options must equal tables made afresh for them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "../src/coherent_atlas.hpp"
#include "fixtures.hpp"
#include "ss/synth/options.hpp"

namespace {

using ss::synth::Options;
namespace fields = ss::fields;
namespace detail = ss::synth::detail;

bool same(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return a.empty() == b.empty();
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

bool same(const detail::AtlasTables& a, const detail::AtlasTables& b) {
  return a.luminance.width == b.luminance.width && a.luminance.height == b.luminance.height &&
         a.luminance.pad == b.luminance.pad && a.luminance.data == b.luminance.data && same(a.tone, b.tone) &&
         same(a.feedback_tone, b.feedback_tone) && a.tone_and_luminance == b.tone_and_luminance &&
         same(a.band_distance, b.band_distance) && a.stride == b.stride && a.origin == b.origin;
}

// Values of the field other than its default's, inside its range: a flipped bool, the other
// choices, and numbers a step and a factor away.
std::vector<fields::Value> other_values(const fields::Field<Options>& f, const Options& o) {
  const fields::Value v = f.read(o);
  std::vector<fields::Value> out;
  switch (f.kind) {
    case fields::Kind::Bool: out.push_back(!std::get<bool>(v)); break;
    case fields::Kind::Choice:
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(f.choices.size()); ++i) {
        if (i != std::get<std::int64_t>(v)) out.push_back(i);
      }
      break;
    case fields::Kind::Int: {
      const std::int64_t i = std::get<std::int64_t>(v);
      for (std::int64_t d : {-2, -1, 1, 2}) out.push_back(i + d);
      break;
    }
    case fields::Kind::Count: out.push_back(std::get<std::uint64_t>(v) + 1); break;
    case fields::Kind::Real: {
      const double r = std::get<double>(v);
      for (double x : {r * 0.5, r * 1.5, r + 1, r + 0.25, r - 0.25}) out.push_back(x);
      break;
    }
    case fields::Kind::Text: break;
  }
  return out;
}

TEST(AtlasTables, TheKeptTablesAreThoseOfTheOptionsAskedFor) {
  const ss::StyleAtlas atlas = ss::synth::testing::random_atlas(5, 40, 6, 8);
  for (const char* preset : {"coherent", "paper"}) {
    const Options base = ss::synth::preset(preset);
    int changed = 0;
    for (const fields::Field<Options>& f : ss::synth::option_fields()) {
      for (const fields::Value& value : other_values(f, base)) {
        Options o = base;
        try {
          f.write(o, value);
          o.check();
        } catch (const std::exception&) {
          continue;  // out of the field's range, or refused with the others
        }
        for (const bool guide : {false, true}) {
          detail::atlas_tables(atlas, base, guide);  // the base options' tables are kept
          const auto kept = detail::atlas_tables(atlas, o, guide);
          const detail::AtlasTables fresh(atlas, o, guide, detail::AtlasTables::Make{});
          EXPECT_TRUE(same(*kept, fresh)) << preset << ": " << f.name << " changed, band guide " << guide;
        }
        ++changed;
      }
    }
    EXPECT_GT(changed, 60) << preset;  // most fields have several values in range
  }
}

}  // namespace
