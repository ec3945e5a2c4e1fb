// The silhouette pass reads only clean angles: the angle map (clean_angles.hpp) against its
// definition, and on a drawn sphere whose band holds a "shadow" over a run of angles, both
// presets' bands copy none of it and keep the outline all around (and copy it when the atlas's
// surroundings are forgotten, so the check can fail).
#include "../src/clean_angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fixtures.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

using detail::CleanAngles;
using testing::atlas_from;
using testing::ellipsoid;

Surroundings with_run(int sectors, double from, double to, RimKind kind, RimKind rest = RimKind::Outline) {
  Surroundings s;
  s.sectors.assign(static_cast<std::size_t>(sectors), RimSector{rest, rest == RimKind::Outline ? 2.0 : 0.0});
  override_surroundings(s, std::to_string(from) + ":" + std::to_string(to) + "=" + std::string(to_string(kind)), sectors);
  return s;
}

TEST(CleanAngles, CleanAnglesStayAndTheOthersGoToTheNearestCleanRun) {
  EXPECT_EQ(CleanAngles(Surroundings{}).map(123.4), 123.4);
  const Surroundings s = with_run(72, 200, 300, RimKind::Shadow);
  const CleanAngles m(s);
  EXPECT_FALSE(m.none());
  for (double a = -360; a < 720; a += 0.37) {
    const double r = m.map(a);
    EXPECT_TRUE(s.clean(s.sector_of(r))) << a << " -> " << r;
    if (s.clean(s.sector_of(a))) {
      EXPECT_EQ(r, a);
    }
  }
  // Mirrored at the nearer end, half a sector in: continuous where the runs meet.
  EXPECT_NEAR(m.map(200.001), 197.5 - 0.001, 1e-9);
  EXPECT_NEAR(m.map(230), 167.5, 1e-9);
  EXPECT_NEAR(m.map(299.999), 302.5 + 0.001, 1e-9);
  EXPECT_NEAR(m.map(280), 322.5, 1e-9);
  // A clean run shorter than the run it stands for is walked back and forth.
  const Surroundings narrow = with_run(72, 20, 340, RimKind::Backdrop);  // clean: 340 to 20
  const CleanAngles n(narrow);
  for (double a = 0; a < 360; a += 1.3) EXPECT_TRUE(narrow.clean(narrow.sector_of(n.map(a)))) << a;
  EXPECT_NEAR(n.map(20 + 37.5), 345.0, 1e-9);  // 37.5 in, folded back in the clean span of 35: 32.5
  EXPECT_TRUE(CleanAngles(with_run(36, 0, 360, RimKind::Marks)).none());
}

// A sphere drawn with a grey inside, a 2 px ink ring outside its rim and paper, and a dark
// "shadow" beyond the ring from 205 to 295 degrees, which its surroundings mark 200 to 300.
StyleAtlas shadowed_atlas(bool marked) {
  const int r = 40, margin = 14;
  const double c = r + margin;
  StyleAtlas a = atlas_from(r, margin, {240, 236, 228}, [&](int x, int y, cv::Vec3d, bool inside) -> cv::Vec3b {
    const double d = std::hypot(x - c, y - c) - r;
    double angle = std::atan2(-(y - c), x - c) * 180 / 3.141592653589793;
    if (angle < 0) angle += 360;
    const int grain = (x * 7 + y * 13) % 5;
    if (inside) return cv::Vec3b(150 + grain, 150 + grain, 150 + grain);
    if (d < 2) return {30, 30, 36};
    if (angle > 205 && angle < 295) return {60, 60, 90};
    return cv::Vec3b(240 - grain, 236 - grain, 228 - grain);
  });
  if (marked) a.surroundings = with_run(72, 200, 300, RimKind::Shadow);
  return a;
}

TEST(CleanAngles, BothPresetsCopyNoShadowAndKeepTheOutlineAllAround) {
  const GBuffer gb = ellipsoid(170, 150, 84.3, 76.1, 60, 48, 50);
  for (const char* name : {"coherent", "paper"}) {
    SCOPED_TRACE(name);
    int inked[2] = {0, 0};  // the ring's inked pixels, forgotten and marked
    for (const bool marked : {false, true}) {
      const Result res = synthesize(shadowed_atlas(marked), gb, preset(name));
      int shadow = 0, ring = 0, ring_inked = 0;
      for (int y = 0; y < gb.mask.rows; ++y) {
        for (int x = 0; x < gb.mask.cols; ++x) {
          if (!gb.in_band(x, y)) continue;
          const cv::Vec3b p = res.rgb.at<cv::Vec3b>(y, x);
          shadow += p == cv::Vec3b(60, 60, 90);
          if (gb.band_distance.at<float>(y, x) <= 1.0f) {
            ++ring;
            ring_inked += p == cv::Vec3b(30, 30, 36);
          }
        }
      }
      std::printf("%s marked %d: shadow %d ring %d inked %d\n", name, int(marked), shadow, ring, ring_inked);
      inked[marked] = ring_inked;
      if (marked) {
        EXPECT_EQ(shadow, 0);
        // Measured 308 of 310 (coherent) and 271 (paper: its window search loses a few pixels at
        // the ellipse's steps wherever it reads).
        const double keeps = std::string(name) == "coherent" ? 0.97 : 0.85;
        EXPECT_GT(ring_inked, keeps * ring) << ring_inked << " of " << ring;
        // Behind the shadow the ring is kept as well as where every angle is read as it is (the
        // paper's search compares the output's neighbourhood turned as its start was: 246 without).
        EXPECT_GE(ring_inked, inked[0] - 3) << ring_inked << " marked, " << inked[0] << " forgotten";
      } else {
        EXPECT_GT(shadow, 200);  // forgotten, the shadow is copied
      }
    }
  }
}

TEST(CleanAngles, NoCleanAngleLeavesTheBandToThePaper) {
  StyleAtlas a = shadowed_atlas(true);
  a.surroundings = with_run(72, 0, 360, RimKind::Marks);
  const GBuffer gb = ellipsoid(120, 110, 60, 55, 40, 35, 40);
  const Result res = synthesize(a, gb, Options{});
  EXPECT_EQ(res.band_pixels, 0);
  EXPECT_EQ(cv::countNonZero(res.coverage), cv::countNonZero(gb.mask));
}

}  // namespace
}  // namespace ss::synth
