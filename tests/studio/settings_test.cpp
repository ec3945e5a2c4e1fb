// The page's settings JSON against the registries it is read through: every field of every section
// is read back as written (its description's default, then a value changed), and what the flags
// refuse, the JSON refuses with the field's section and name.
#include <gtest/gtest.h>

#include "settings.hpp"
#include "ss/core/fields_json.hpp"
#include "ss/synth/options.hpp"

namespace {

using ss::studio::parse_settings;
using ss::studio::settings_json;

TEST(StudioSettings, EveryDescribedDefaultReadsBackAsTheDefault) {
  const nlohmann::json d = ss::studio::describe_settings();
  nlohmann::json settings = nlohmann::json::object();
  std::size_t fields = 0;
  for (const auto& [section, list] : d["sections"].items()) {
    for (const auto& f : list) {
      settings[section][f["name"].get<std::string>()] = f["default"];
      ++fields;
    }
  }
  EXPECT_EQ(fields, ss::synth::option_fields().size() + ss::analogy::option_fields().size() + 8 + 5);
  EXPECT_EQ(settings_json(parse_settings(settings)), settings_json({}));
}

TEST(StudioSettings, ThePaperPresetReadsBackAsThePaperPreset) {
  const nlohmann::json paper = ss::studio::describe_settings()["presets"]["paper"];
  const ss::studio::RenderSettings s = parse_settings(paper);
  EXPECT_EQ(ss::fields::to_json(ss::synth::option_fields(), s.synth),
            ss::fields::to_json(ss::synth::option_fields(), ss::synth::preset("paper")));
}

TEST(StudioSettings, ValuesAreReadAsTheirFlagsRead) {
  const auto s = parse_settings({{"camera", {{"azimuth", -40.5}, {"width", 400}, {"ortho", true}}},
                                 {"synth", {{"window", 5}, {"search", "targeted"}, {"silhouette", "off"}, {"seed", 7}}},
                                 {"analogy", {{"kappa", 2}}},
                                 {"mesh", {{"normals", "face"}, {"weld", "on"}}}});
  EXPECT_EQ(s.camera.azimuth, -40.5);
  EXPECT_EQ(s.camera.width, 400);
  EXPECT_TRUE(s.camera.ortho);
  EXPECT_EQ(s.synth.window, 5);
  EXPECT_EQ(s.synth.search, ss::synth::Search::Targeted);
  EXPECT_FALSE(s.synth.silhouette);
  EXPECT_EQ(s.synth.seed, 7u);
  EXPECT_EQ(s.analogy.kappa, 2.0);
  EXPECT_EQ(s.load.normals, ss::mesh::NormalMode::Face);
  EXPECT_TRUE(s.load.weld);
}

void expect_refused(const nlohmann::json& j, const std::string& message) {
  try {
    parse_settings(j);
    ADD_FAILURE() << j.dump() << " was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
  }
}

TEST(StudioSettings, RefusalsNameTheSectionAndField) {
  expect_refused({{"synth", {{"window", 4}}}}, "synth.window = 4: expected an odd number from 1 to 31");
  expect_refused({{"synth", {{"windw", 3}}}}, "synth.windw: no such field");
  expect_refused({{"synth", {{"window", 3.5}}}}, "synth.window = '3.5': expected an integer");
  expect_refused({{"synth", {{"search", "magic"}}}}, "synth.search = 'magic'");
  expect_refused({{"synth", {{"seed", -1}}}}, "synth.seed");
  expect_refused({{"camera", {{"elevation", 91}}}}, "camera.elevation = 91");
  expect_refused({{"camera", {{"width", nlohmann::json::array()}}}}, "camera.width: expected a number");
  expect_refused({{"synth", {{"order", "random"}}}}, "synth.order = 'random': expected scanline for search coherent");
  expect_refused({{"lens", nlohmann::json::object()}}, "settings.lens: no such section");
  expect_refused(nlohmann::json::array(), "settings: expected a JSON object");
}

}  // namespace
