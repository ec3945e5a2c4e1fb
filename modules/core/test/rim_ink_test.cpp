// Whether a drawing's rim carries ink: a drawn sphere with and without an ink ring just outside its
// rim, rings too faint or too far out to count, and the calibration's sectors where they are known.
#include "ss/core/rim_ink.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace ss {
namespace {

constexpr double kPaper = 240, kSphere = 120;

// A 40 px disc of grey on paper, its edge smoothed over 1 px across the rim, and optionally a ring
// `dark` levels below the paper from `from` to `to` px beyond the rim (also smoothed).
StyleAtlas drawn_sphere(double dark = 0, double from = 0, double to = 0) {
  StyleAtlas a;
  a.radius = 40;
  a.margin = 16;
  const int side = 2 * (40 + 16) + 1;
  a.center = {side / 2.0 - 0.5, side / 2.0 - 0.5};
  a.rgb = cv::Mat(side, side, CV_8UC3);
  a.background = cv::Vec3b(240, 240, 240);
  const auto cover = [](double d, double edge) { return std::clamp(edge - d + 0.5, 0.0, 1.0); };
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const double d = std::hypot(x - a.center.x, y - a.center.y) - a.radius;  // px beyond the rim
      double v = kPaper + (kSphere - kPaper) * cover(d, 0);
      if (dark > 0) v -= dark * cover(d, to) * (1 - cover(d, from));
      a.rgb.at<cv::Vec3b>(y, x) = cv::Vec3b::all(static_cast<unsigned char>(std::lround(v)));
    }
  }
  return a;
}

TEST(RimInk, AnInkRingJustOutsideTheRimIsInkAndBarePaperIsNot) {
  const RimInk bare = rim_ink(drawn_sphere(), 3.5);
  EXPECT_FALSE(bare.inked);
  EXPECT_LT(bare.contrast, 5);  // the sphere's own smoothed edge lies inside the first px, left out
  EXPECT_TRUE(std::isnan(bare.outline_share));
  const RimInk ring = rim_ink(drawn_sphere(150, 0, 2.5), 3.5);
  EXPECT_TRUE(ring.inked);
  EXPECT_NEAR(ring.contrast, 150, 2);
}

TEST(RimInk, AFaintRingOrOneBeyondTheReachIsNotInk) {
  EXPECT_FALSE(rim_ink(drawn_sphere(kRimInkContrast - 10, 0, 2.5), 3.5).inked);
  EXPECT_TRUE(rim_ink(drawn_sphere(kRimInkContrast + 10, 0, 2.5), 3.5).inked);
  const StyleAtlas far = drawn_sphere(150, 6, 8);  // a ring 6 to 8 px out
  EXPECT_FALSE(rim_ink(far, 3.5).inked);
  EXPECT_TRUE(rim_ink(far, 8).inked);
}

TEST(RimInk, KnownSurroundingsDecideByTheirShareOfOutlineAmongTheCleanSectors) {
  StyleAtlas a = drawn_sphere(150, 0, 2.5);  // the image's ring is not read when the sectors are known
  const auto sectors = [&](int outline, int paper, int shadow) {
    a.surroundings.sectors.clear();
    for (int i = 0; i < outline; ++i) a.surroundings.sectors.push_back({RimKind::Outline, 2.5});
    for (int i = 0; i < paper; ++i) a.surroundings.sectors.push_back({RimKind::Paper, 0});
    for (int i = 0; i < shadow; ++i) a.surroundings.sectors.push_back({RimKind::Shadow, 0});
    return rim_ink(a, 3.5);
  };
  const RimInk most = sectors(40, 32, 0);
  EXPECT_TRUE(most.inked);
  EXPECT_NEAR(most.outline_share, 40.0 / 72, 1e-12);
  EXPECT_TRUE(std::isnan(most.contrast));
  EXPECT_FALSE(sectors(30, 42, 0).inked);
  EXPECT_TRUE(sectors(30, 20, 22).inked);  // a shadow is no clean sector: 30 of 50
  EXPECT_FALSE(sectors(0, 0, 72).inked);   // no clean sector at all
}

// The bundled styles, out to the default inner band's reach (3.5 px): the two outlined ones carry
// ink, the wash and the stipple meet bare paper.
TEST(RimInk, TheBundledOutlinedStylesCarryInkAndTheOthersDoNot) {
  for (const auto& [name, inked] : {std::pair<std::string, bool>{"pencil_hatching", true}, {"toon_grain_outlined", true},
                                    {"watercolor_wash", false}, {"ink_stipple", false}}) {
    SCOPED_TRACE(name);
    const RimInk ink = rim_ink(load_atlas(std::string(SS_SOURCE_DIR) + "/data/styles/" + name + ".json"), 3.5);
    std::printf("%s: contrast %.1f\n", name.c_str(), ink.contrast);
    EXPECT_EQ(ink.inked, inked);
    EXPECT_GT(std::abs(ink.contrast - kRimInkContrast), 30);  // far from the line either way
  }
}

TEST(RimInk, RefusesAReachOutsideTheMargin) {
  const StyleAtlas a = drawn_sphere();
  for (const double bad : {-1.0, 16.5, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(rim_ink(a, bad), std::invalid_argument) << bad;
  }
  EXPECT_NO_THROW(rim_ink(a, 16));
  // A reach under 1 px would read only the sphere's own smoothed edge (about 60 levels below this
  // paper at the rim): nothing is read, and nothing is ink.
  for (const double short_reach : {0.0, 0.5, 0.99}) {
    const RimInk none = rim_ink(a, short_reach);
    EXPECT_FALSE(none.inked) << short_reach;
    EXPECT_TRUE(std::isnan(none.contrast)) << short_reach;
  }
}

}  // namespace
}  // namespace ss
