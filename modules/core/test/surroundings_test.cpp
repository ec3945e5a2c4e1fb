// What lies around a drawn sphere: sectors and angles, the JSON round trip through an atlas file
// with its paper sample, overrides, and the refusals.
#include "ss/core/surroundings.hpp"

#include <gtest/gtest.h>

#include <string>

#include "ss/core/atlas.hpp"
#include "ss/core/check.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss {
namespace {

Surroundings outlined_with_shadow() {
  Surroundings s;
  for (int i = 0; i < 72; ++i) {
    const bool shadow = i >= 42 && i < 58;  // 210 to 290 degrees
    s.sectors.push_back({shadow ? RimKind::Shadow : RimKind::Outline, shadow ? 0.0 : 2.0 + 0.01 * i});
  }
  return s;
}

TEST(Surroundings, SectorsCoverTheCircleCounterClockwiseFromTheRight) {
  const Surroundings s = outlined_with_shadow();
  EXPECT_DOUBLE_EQ(s.sector_deg(), 5.0);
  EXPECT_EQ(s.sector_of(0), 0);
  EXPECT_EQ(s.sector_of(4.999), 0);
  EXPECT_EQ(s.sector_of(5), 1);
  EXPECT_EQ(s.sector_of(-0.001), 71);
  EXPECT_EQ(s.sector_of(720 + 270), 54);
  EXPECT_FALSE(s.clean(s.sector_of(270)));
  EXPECT_TRUE(s.clean(s.sector_of(90)));
  EXPECT_EQ(s.clean_count(), 72 - 16);
  EXPECT_TRUE(Surroundings{}.clean(3));  // nothing known: every angle is clean
}

TEST(Surroundings, RoundTripThroughAnAtlasFileWithItsPaperSample) {
  testing::TempDir dir;
  cv::Mat img(101, 121, CV_8UC3, cv::Scalar(240, 230, 220));
  cv::randu(img(cv::Rect(20, 10, 80, 80)), 0, 256);
  StyleAtlas atlas = StyleAtlas::from_image(img, 60.25, 50.5, 38.0, 8, cv::Vec3b(240, 230, 220));
  atlas.surroundings = outlined_with_shadow();
  atlas.paper = cv::Mat(24, 30, CV_8UC3);
  cv::randu(atlas.paper, 200, 256);
  save_atlas(dir.file("s.json"), atlas);
  const StyleAtlas back = load_atlas(dir.file("s.json"));
  ASSERT_EQ(back.surroundings.size(), 72);
  for (int i = 0; i < 72; ++i) {
    EXPECT_EQ(back.surroundings.sectors[i].kind, atlas.surroundings.sectors[i].kind);
    EXPECT_NEAR(back.surroundings.sectors[i].outline_px, atlas.surroundings.sectors[i].outline_px, 0.005);
  }
  EXPECT_EQ(cv::norm(back.paper, atlas.paper, cv::NORM_INF), 0);
  EXPECT_EQ(load_atlas_json(dir.file("s.json"))["paper_sample"]["image"], "s_paper.png");
  // Without them the fields are absent and the atlas reads back with none.
  atlas.surroundings = {};
  atlas.paper = cv::Mat();
  save_atlas(dir.file("t.json"), atlas);
  const nlohmann::json j = load_atlas_json(dir.file("t.json"));
  EXPECT_FALSE(j.contains("surroundings") || j.contains("paper_sample"));
  EXPECT_FALSE(load_atlas(dir.file("t.json")).surroundings.known());
}

TEST(Surroundings, MalformedFieldsAreRefusedNamingTheField) {
  testing::TempDir dir;
  cv::Mat img(61, 61, CV_8UC3, cv::Scalar(240, 230, 220));
  StyleAtlas atlas = StyleAtlas::from_image(img, 30, 30, 20, 8);
  atlas.surroundings = outlined_with_shadow();
  atlas.paper = cv::Mat(16, 16, CV_8UC3, cv::Scalar(1, 2, 3));
  save_atlas(dir.file("a.json"), atlas);
  const nlohmann::json good = load_atlas_json(dir.file("a.json"));
  const auto refused = [&](nlohmann::json j, const std::string& says) {
    const std::string p = dir.write("bad.json", j.dump());
    try {
      load_atlas(p);
      ADD_FAILURE() << "accepted " << j.dump().substr(0, 200);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  nlohmann::json j = good;
  j["surroundings"]["kind"][3] = "puddle";
  refused(j, "surroundings.kind[3]");
  j = good;
  j["surroundings"]["outline_px"].erase(0);
  refused(j, "surroundings.kind");
  j = good;
  j["surroundings"]["outline_px"][50] = 3.0;  // a shadow sector with a width
  refused(j, "surroundings.outline_px[50]");
  j = good;
  j["paper_sample"]["size"] = {10, 10};
  refused(j, "paper_sample.size");
  j = good;
  j["paper_sample"]["image"] = "../elsewhere.png";
  refused(j, "outside the atlas's folder");
}

TEST(Surroundings, OverridesSetRangesOfSectorsAndCrossZero) {
  Surroundings s = outlined_with_shadow();
  override_surroundings(s, "200:300=outline,330:30=table-edge");
  EXPECT_EQ(s.clean_count(), 72 - 12);  // 330 to 30: 12 sectors
  EXPECT_EQ(s.sectors[s.sector_of(250)].kind, RimKind::Outline);
  EXPECT_NEAR(s.sectors[s.sector_of(250)].outline_px, 2.27, 0.06);  // the measured outlines' median
  EXPECT_EQ(s.sectors[s.sector_of(359)].kind, RimKind::TableEdge);
  EXPECT_EQ(s.sectors[s.sector_of(20)].outline_px, 0.0);
  Surroundings none;
  override_surroundings(none, "0:360=paper,260:280=shadow", 36);
  EXPECT_EQ(none.size(), 36);
  EXPECT_EQ(none.clean_count(), 34);
  for (const char* bad : {"", "200-300=shadow", "10:20=puddle", "10:10=paper", "10:400=paper", "a:20=paper", "10:20"}) {
    Surroundings t;
    EXPECT_THROW(override_surroundings(t, bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace ss
