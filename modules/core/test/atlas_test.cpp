#include "ss/core/atlas.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "ss/core/check.hpp"
#include "ss/core/image_io.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss {
namespace {

StyleAtlas make_atlas() {
  cv::Mat img(101, 121, CV_8UC3, cv::Scalar(240, 230, 220));
  cv::randu(img(cv::Rect(20, 10, 80, 80)), 0, 256);
  return StyleAtlas::from_image(img, 60.25, 50.5, 38.0, 8, cv::Vec3b(240, 230, 220));
}

TEST(Atlas, NormalToPixelToNormalRoundTripOverTheWholeDisc) {
  const StyleAtlas atlas = make_atlas();
  for (double inset : {1.0, 0.95}) {
    double worst = 0;
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; j <= 200; ++j) {
        const double x = -1 + i / 100.0, y = -1 + j / 100.0;
        if (x * x + y * y > 1.0) continue;
        const cv::Vec3d n(x, y, std::sqrt(std::max(0.0, 1 - x * x - y * y)));
        const cv::Vec3d back = atlas.pixel_to_normal(atlas.normal_to_pixel(n, inset), inset);
        worst = std::max(worst, cv::norm(n - back));
      }
    }
    EXPECT_LT(worst, 1e-4) << "inset " << inset;
  }
}

TEST(Atlas, MappingConvention) {
  const StyleAtlas atlas = make_atlas();
  const cv::Point2d c = atlas.normal_to_pixel({0, 0, 1});
  EXPECT_NEAR(c.x, atlas.center.x, 1e-12);
  const cv::Point2d right = atlas.normal_to_pixel({1, 0, 0});
  EXPECT_NEAR(right.x, atlas.center.x + atlas.radius, 1e-12);
  const cv::Point2d up = atlas.normal_to_pixel({0, 1, 0}, 0.9);
  EXPECT_NEAR(up.y, atlas.center.y - 0.9 * atlas.radius, 1e-12);  // y up in normals, down in pixels
  const cv::Vec3d outside = atlas.pixel_to_normal({atlas.center.x + 2 * atlas.radius, atlas.center.y});
  EXPECT_NEAR(outside[0], 1.0, 1e-12);
  EXPECT_NEAR(outside[2], 0.0, 1e-12);
  const cv::Point2d rim = atlas.rim_point(0, -3);
  EXPECT_NEAR(rim.y, atlas.center.y + atlas.radius, 1e-12);
}

TEST(Atlas, FromImageKeepsSubPixelCentreAndMargin) {
  const StyleAtlas atlas = make_atlas();
  EXPECT_EQ(atlas.margin, 8);
  EXPECT_GE(atlas.available_margin(), 8);
  // The pixel at the disc centre is copied, not resampled.
  cv::Mat img(60, 60, CV_8UC3, cv::Scalar(0, 0, 0));
  img.at<cv::Vec3b>(30, 31) = {1, 2, 3};
  const StyleAtlas a = StyleAtlas::from_image(img, 31, 30, 10, 4);
  EXPECT_EQ(a.rgb.at<cv::Vec3b>(int(a.center.y), int(a.center.x)), cv::Vec3b(1, 2, 3));
}

TEST(Atlas, FromImagePadsBeyondTheImageWithBackground) {
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(9, 9, 9));
  const StyleAtlas a = StyleAtlas::from_image(img, 19.5, 19.5, 19.5, 10, cv::Vec3b(200, 100, 50));
  EXPECT_EQ(a.rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(200, 100, 50));
}

TEST(Atlas, EstimatesBackgroundFromOutsideTheDisc) {
  cv::Mat img(200, 200, CV_8UC3, cv::Scalar(250, 240, 200));
  cv::circle(img, {100, 100}, 50, cv::Scalar(10, 10, 10), -1);
  const cv::Vec3b bg = estimate_background(img, {100, 100}, 50);
  EXPECT_EQ(bg, cv::Vec3b(250, 240, 200));
}

TEST(Atlas, WriteThenReadIsEqual) {
  testing::TempDir dir;
  const StyleAtlas atlas = make_atlas();
  save_atlas(dir.file("style.json"), atlas, {{"source", "test"}});
  const StyleAtlas back = load_atlas(dir.file("style.json"));
  EXPECT_EQ(cv::norm(atlas.rgb, back.rgb, cv::NORM_INF), 0);
  EXPECT_EQ(back.center, atlas.center);  // exact: doubles round-trip through JSON
  EXPECT_EQ(back.radius, atlas.radius);
  EXPECT_EQ(back.margin, atlas.margin);
  EXPECT_EQ(back.background, atlas.background);
  EXPECT_EQ(load_atlas_json(dir.file("style.json"))["source"], "test");
  EXPECT_EQ(testing::count_temporaries(dir.path()), 0);
}

class AtlasRefusal : public ::testing::Test {
 protected:
  void SetUp() override { save_atlas(dir.file("a.json"), make_atlas()); }
  nlohmann::json json() { return load_atlas_json(dir.file("a.json")); }
  void expect_refused(const std::string& text, const std::string& fragment) {
    const std::string p = dir.write("bad.json", text);
    try {
      load_atlas(p);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  }
  testing::TempDir dir;
};

TEST_F(AtlasRefusal, MalformedJson) { expect_refused("{\"atlas\": [", "not valid JSON"); }
TEST_F(AtlasRefusal, NotAnObject) { expect_refused("[1, 2]", "object"); }
TEST_F(AtlasRefusal, MissingAtlas) { expect_refused("{\"background\": [1,2,3]}", "missing field \"atlas\""); }

TEST_F(AtlasRefusal, MissingRadius) {
  auto j = json();
  j["atlas"].erase("radius");
  expect_refused(j.dump(), "atlas.radius");
}

TEST_F(AtlasRefusal, WrongTypes) {
  auto j = json();
  j["atlas"]["center"] = "middle";
  expect_refused(j.dump(), "atlas.center");
  j = json();
  j["background"] = {1, 2};
  expect_refused(j.dump(), "background");
  j = json();
  j["atlas"]["image"] = 5;
  expect_refused(j.dump(), "atlas.image");
}

TEST_F(AtlasRefusal, SizeDisagreesWithImage) {
  auto j = json();
  j["atlas"]["size"] = {10, 10};
  expect_refused(j.dump(), "atlas.size");
}

TEST_F(AtlasRefusal, DiscOutsideImage) {
  auto j = json();
  j["atlas"]["radius"] = 500;
  expect_refused(j.dump(), "atlas.margin");
}

TEST_F(AtlasRefusal, ImageOutsideItsFolderUnlessAllowed) {
  auto j = json();
  std::filesystem::create_directory(dir.file("sub"));
  j["atlas"]["image"] = "../a.png";
  const std::string p = dir.write("sub/a.json", j.dump());
  EXPECT_THROW(load_atlas(p), InputError);
  j["atlas"]["image"] = dir.file("a.png");  // absolute
  dir.write("sub/a.json", j.dump());
  EXPECT_THROW(load_atlas(p), InputError);
  EXPECT_NO_THROW(load_atlas(p, {.allow_image_outside_folder = true}));
}

TEST_F(AtlasRefusal, MissingImage) {
  auto j = json();
  j["atlas"]["image"] = "gone.png";
  expect_refused(j.dump(), "gone.png': no such file");
  // The same atlas named by a path relative to the working folder (an app run in the style's
  // folder): the missing image is still reported missing, not outside the folder.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  try {
    load_atlas("bad.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gone.png': no such file"), std::string::npos) << e.what();
  }
  std::filesystem::current_path(cwd);
}

TEST(Atlas, CheckRefusesNonsense) {
  StyleAtlas a = make_atlas();
  a.radius = 1;
  EXPECT_THROW(a.check(), std::invalid_argument);
  EXPECT_THROW(StyleAtlas::from_image(cv::Mat(10, 10, CV_8UC3), 5, 5, -3), std::invalid_argument);
  EXPECT_THROW(StyleAtlas::from_image(cv::Mat(10, 10, CV_8UC3), 500, 5, 3), std::invalid_argument);
}

}  // namespace
}  // namespace ss
