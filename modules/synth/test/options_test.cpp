#include "ss/synth/options.hpp"
#include "ss/synth/compose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ss_testing/fields_contract.hpp"

namespace ss::synth {
namespace {

std::string message_of(const Options& o) {
  try {
    o.check();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Options, DefaultsAreTheCoherentModeAndThePaperIsAPreset) {
  const Options d;
  EXPECT_NO_THROW(d.check());
  EXPECT_EQ(d.search, Search::Coherent);
  EXPECT_EQ(d.window, 3);
  EXPECT_EQ(preset("coherent").search, Search::Coherent);
  EXPECT_EQ(preset("coherent").window, 3);
  const Options o = preset("paper");
  EXPECT_NO_THROW(o.check());
  EXPECT_EQ(o.init, Init::Envmap);
  EXPECT_EQ(o.search, Search::Targeted);
  EXPECT_EQ(o.window, 5);
  EXPECT_EQ(o.patch, 5);
  EXPECT_EQ(o.weighting, Weighting::Gaussian);
  EXPECT_EQ(o.feature, Feature::Luminance);
  EXPECT_EQ(o.order, Order::Scanline);
  EXPECT_EQ(o.passes, 1);
  EXPECT_TRUE(o.silhouette);
  EXPECT_EQ(o.band, 10);
}

TEST(Options, CoherentRefusesTheSettingsItWouldIgnore) {
  Options o;
  o.order = Order::Random;
  EXPECT_EQ(message_of(o), "order = 'random': expected scanline for search coherent (preset paper has the others)");
  o = {};
  o.feature = Feature::Rgb;
  EXPECT_NE(message_of(o).find("feature = 'rgb'"), std::string::npos);
  o = {};
  o.init = Init::Noise;
  EXPECT_NE(message_of(o).find("init = 'noise'"), std::string::npos);
  o.search = Search::Targeted;
  EXPECT_EQ(message_of(o), "");
  o = {};
  o.tone_shift = 1.5;
  EXPECT_NE(message_of(o).find("tone_shift = 1.5"), std::string::npos);
  o = {};
  o.shift_speed = -1;
  EXPECT_NE(message_of(o).find("shift_speed = -1"), std::string::npos);
  o = {};
  o.shift_speed_span = 0;
  EXPECT_NE(message_of(o).find("shift_speed_span = 0"), std::string::npos);
  o = {};
  o.shift_speed = 0;  // off
  EXPECT_EQ(message_of(o), "");
  o = {};
  o.tone_inset = 0;
  EXPECT_NE(message_of(o).find("tone_inset = 0"), std::string::npos);
  o = {};
  o.tone_inset = 1.01;
  EXPECT_NE(message_of(o).find("tone_inset = 1.01"), std::string::npos);
  o = {};
  o.tone_balance = -0.5;
  EXPECT_NE(message_of(o).find("tone_balance = -0.5"), std::string::npos);
  o = {};
  o.tone_balance = 0;  // off
  EXPECT_EQ(message_of(o), "");
  o = {};
  o.rim_anchor = 16.5;
  EXPECT_NE(message_of(o).find("rim_anchor = 16.5"), std::string::npos);
  o = {};
  o.rim_anchor = -1;
  EXPECT_NE(message_of(o).find("rim_anchor = -1"), std::string::npos);
  o = {};
  o.rim_anchor = std::nan("");
  EXPECT_NE(message_of(o).find("rim_anchor = nan"), std::string::npos);
  o = {};
  o.rim_anchor = 0;  // off
  EXPECT_EQ(message_of(o), "");
  o = {};
  o.band_guide = -1;
  EXPECT_NE(message_of(o).find("band_guide = -1"), std::string::npos);
  o = {};
  o.band_guide = 0;  // off: the paper's band pass
  EXPECT_EQ(message_of(o), "");
  o = {};
  o.feedback_radius = 0;
  EXPECT_NE(message_of(o).find("feedback_radius = 0"), std::string::npos);
  o = {};
  o.coherence_factor = 0;
  EXPECT_NE(message_of(o).find("coherence_factor"), std::string::npos);
}

TEST(Options, RefusesNonsenseNamingTheField) {
  Options o;
  o.window = 4;
  EXPECT_EQ(message_of(o), "window = 4: expected an odd number from 1 to 31");
  o = {};
  o.patch = 0;
  EXPECT_NE(message_of(o).find("patch = 0"), std::string::npos);
  o = {};
  o.band = -1;
  EXPECT_NE(message_of(o).find("band = -1"), std::string::npos);
  o = {};
  o.sigma = 0;
  EXPECT_NE(message_of(o).find("sigma"), std::string::npos);
  o = {};
  o.inset = 1.5;
  EXPECT_NE(message_of(o).find("inset"), std::string::npos);
  o = {};
  o.passes = 0;
  EXPECT_NE(message_of(o).find("passes"), std::string::npos);
  o = {};
  o.threads = -2;
  EXPECT_NE(message_of(o).find("threads"), std::string::npos);
  o = {};
  o.interval = 0;
  EXPECT_NE(message_of(o).find("interval"), std::string::npos);
}

TEST(Options, NamesRoundTripAndUnknownNamesAreRefused) {
  for (auto v : {Init::Envmap, Init::Noise}) EXPECT_EQ(parse_init(to_string(v)), v);
  for (auto v : {Search::Targeted, Search::Envmap, Search::FullFlann, Search::FullExact, Search::Coherent}) EXPECT_EQ(parse_search(to_string(v)), v);
  for (auto v : {Weighting::Gaussian, Weighting::Uniform}) EXPECT_EQ(parse_weighting(to_string(v)), v);
  for (auto v : {Feature::Luminance, Feature::Rgb}) EXPECT_EQ(parse_feature(to_string(v)), v);
  for (auto v : {Order::Scanline, Order::Random, Order::Interval}) EXPECT_EQ(parse_order(to_string(v)), v);
  EXPECT_EQ(to_string(Search::FullFlann), "full-flann");
  try {
    parse_search("flann");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "search = 'flann': expected one of targeted | envmap | full-flann | full-exact | coherent");
  }
  EXPECT_THROW(parse_order("Scanline", "--order"), std::invalid_argument);
}

TEST(Options, EveryFieldIsInTheRegistryOnce) {
  ss::testing::expect_registry_covers_struct(option_fields());
  // The registry's names are the struct's, in declaration order (what --stats and Python show).
  EXPECT_EQ(option_fields().front().name, "init");
  EXPECT_EQ(option_fields().back().name, "temporal_drift");
  for (const auto& f : option_fields()) {
    EXPECT_TRUE(f.group == kSearchGroup || f.group == kCoherentGroup || f.group == kTemporalGroup) << f.name;
  }
}

TEST(Options, CheckRefusesWhatTheRegistrysRangesExclude) {
  ss::testing::expect_check_follows_ranges<Options>(option_fields(), [](const Options& o) { o.check(); });
}

// The names are indexed by the enum's value: each value keeps its own name.
TEST(Options, EachEnumValueHasItsName) {
  EXPECT_EQ(to_string(Search::Targeted), "targeted");
  EXPECT_EQ(to_string(Search::Envmap), "envmap");
  EXPECT_EQ(to_string(Search::FullExact), "full-exact");
  EXPECT_EQ(to_string(Search::Coherent), "coherent");
  EXPECT_EQ(to_string(Init::Noise), "noise");
  EXPECT_EQ(to_string(Weighting::Uniform), "uniform");
  EXPECT_EQ(to_string(Feature::Rgb), "rgb");
  EXPECT_EQ(to_string(Order::Random), "random");
  EXPECT_EQ(to_string(Order::Interval), "interval");
  EXPECT_EQ(to_string(static_cast<Order>(9)), "unknown");
}

// The output's fields: declared once, ranges as check() has them, and the Background they give.
TEST(OutputOptions, TheRegistryCoversTheStructAndGivesTheBackground) {
  ss::testing::expect_registry_covers_struct(output_fields());
  ss::testing::expect_check_follows_ranges<OutputOptions>(output_fields(), [](const OutputOptions& o) { o.check(); });
  OutputOptions o;
  for (const char* spelling : {"paper", "paper-flat", "transparent", "color:#203040", "colour:#203040", "#203040", "32,48,64"}) {
    EXPECT_NO_THROW(output_fields()[0].set(o, std::string_view(spelling))) << spelling;
  }
  for (const char* bad : {"purple", "#12345", "300,0,0", "color:", ""}) {
    EXPECT_THROW(output_fields()[0].set(o, std::string_view(bad)), std::invalid_argument) << bad;
  }
  o.background = "transparent";
  o.bit_depth = 16;
  const Background b = background_of(o, 7);
  EXPECT_EQ(b.kind, Background::Kind::Transparent);
  EXPECT_EQ(b.bit_depth, 16);
  EXPECT_EQ(b.seed, 7u);
  o.background = "32,48,64";
  EXPECT_EQ(background_of(o, 0).colour, cv::Vec3b(32, 48, 64));
  o.bit_depth = 12;
  EXPECT_THROW(background_of(o, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ss::synth
