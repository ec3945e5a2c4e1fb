// The output's background (compose.hpp): the spellings, the paper texture (seeded, the sample's
// statistics, no repeats at the sample's size where a tiling repeats exactly), the ink opacity
// against its definition, and the soft alpha: over the paper colour the transparent output is the
// paper-flat one, over white and black the band's paper is gone and its ink stays.
#include "ss/synth/compose.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "ss/core/image.hpp"
#include "ss/core/rng.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth {
namespace {

using testing::atlas_from;
using testing::ellipsoid;

TEST(Compose, BackgroundSpellingsOldAndNew) {
  EXPECT_EQ(parse_background("paper").kind, Background::Kind::Paper);
  EXPECT_EQ(parse_background("paper-flat").kind, Background::Kind::PaperFlat);
  EXPECT_EQ(parse_background("transparent").kind, Background::Kind::Transparent);
  for (const char* s : {"color:#0a141e", "colour:#0A141E", "#0a141e", "10,20,30", "color:10,20,30", "10.0,20,30"}) {
    const Background b = parse_background(s);
    EXPECT_EQ(b.kind, Background::Kind::Colour) << s;
    EXPECT_EQ(b.colour, cv::Vec3b(10, 20, 30)) << s;
  }
  EXPECT_EQ(to_string(parse_background("#0a141e")), "color:#0a141e");
  for (const char* s : {"purple", "color:", "#12345", "1,2", "1,2,3,4", "1,2,256", "1,-2,3", "1.5,2,3", "color:#gg0000"}) {
    EXPECT_THROW(parse_background(s), std::invalid_argument) << s;
  }
}

TEST(Compose, InkOpacityIsTheLeastLayerOverThePaper) {
  const cv::Vec3d paper(200, 190, 180);
  EXPECT_EQ(ink_opacity(paper, paper, 0), 0);
  EXPECT_NEAR(ink_opacity({100, 190, 180}, paper, 0), 0.5, 1e-12);         // half of black over it
  EXPECT_NEAR(ink_opacity({200, 190, 217.5}, paper, 0), 0.5, 1e-12);       // half of white in blue
  EXPECT_NEAR(ink_opacity({0, 0, 0}, paper, 0), 1.0, 1e-12);
  EXPECT_EQ(ink_opacity({190, 180, 170}, paper, 0.1), 0);                   // grain below the floor
  EXPECT_NEAR(ink_opacity({100, 190, 180}, paper, 0.1), 0.5, 1e-12);        // marks above twice it stay
  EXPECT_NEAR(ink_opacity({170, 190, 180}, paper, 0.1), 0.15 * 0.5, 1e-12);  // the ramp between
}

TEST(Compose, PaperTextureIsSeededKeepsTheSampleAndDoesNotRepeat) {
  // A sample of grain: smoothed noise around a paper colour.
  cv::Mat noise(48, 48, CV_32FC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(12));
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.2);
  cv::Mat sample;
  noise.convertTo(sample, CV_8UC3, 1.0, 200);
  const cv::Mat a = paper_texture(sample, {300, 200}, 7), b = paper_texture(sample, {300, 200}, 7);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, paper_texture(sample, {300, 200}, 8), cv::NORM_L1), 0);
  cv::Scalar ms, ds, mt, dt;
  cv::meanStdDev(sample, ms, ds);
  cv::meanStdDev(a, mt, dt);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mt[c], ms[c], 1.0) << c;
    EXPECT_NEAR(dt[c], ds[c], 0.25 * ds[c]) << c;
  }
  // The correlation of the texture with itself shifted by the sample's size: a tiling of the
  // sample has 1 there; random phases have about none.
  const auto correlation = [](const cv::Mat& img, int dx, int dy) {
    cv::Mat y = luminance(img);
    const cv::Rect r1(0, 0, img.cols - dx, img.rows - dy), r2(dx, dy, img.cols - dx, img.rows - dy);
    cv::Mat p = y(r1) - cv::mean(y(r1))[0], q = y(r2) - cv::mean(y(r2))[0];
    return p.dot(q) / std::sqrt(p.dot(p) * q.dot(q));
  };
  EXPECT_LT(std::abs(correlation(a, 48, 0)), 0.1);
  EXPECT_LT(std::abs(correlation(a, 0, 48)), 0.1);
  EXPECT_GT(correlation(a, 1, 0), 0.3);  // the grain's own size is kept
}

// An outlined sphere on grainy paper, with a paper sample.
StyleAtlas outlined_atlas() {
  const int r = 40, margin = 14;
  const double c = r + margin;
  Rng rng(3);
  StyleAtlas a = atlas_from(r, margin, {236, 230, 218}, [&](int x, int y, cv::Vec3d n, bool inside) -> cv::Vec3b {
    const int g = static_cast<int>(rng.below(7)) - 3;
    if (inside) return cv::Vec3b::all(static_cast<uchar>(80 + 120 * std::max(0.0, n[2]) + g));
    if (std::hypot(x - c, y - c) - r < 2.5) return {34, 30, 40};
    return cv::Vec3b(236 + g, 230 + g, 218 + g);
  });
  a.paper = cv::Mat(40, 40, CV_8UC3);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const int g = static_cast<int>(rng.below(7)) - 3;
      a.paper.at<cv::Vec3b>(y, x) = cv::Vec3b(236 + g, 230 + g, 218 + g);
    }
  return a;
}

TEST(Compose, SoftAlphaOverThePaperIsTheDrawingAndOverWhiteOrBlackHasNoPaperHalo) {
  const StyleAtlas atlas = outlined_atlas();
  const GBuffer gb = ellipsoid(150, 130, 74.2, 66.7, 52, 44, 48);
  const Result res = synthesize(atlas, gb, Options{});
  Background flat, clear;
  flat.kind = Background::Kind::PaperFlat;
  clear.kind = Background::Kind::Transparent;
  const cv::Mat opaque = compose(res, gb.mask, atlas, flat), rgba = compose(res, gb.mask, atlas, clear);
  ASSERT_EQ(rgba.type(), CV_8UC4);
  const cv::Vec3d paper(atlas.background);
  int band = 0, band_paper = 0, band_ink = 0;
  double worst_over_paper = 0;
  for (int y = 0; y < gb.mask.rows; ++y) {
    for (int x = 0; x < gb.mask.cols; ++x) {
      const cv::Vec4b p = rgba.at<cv::Vec4b>(y, x);
      const double a = p[3] / 255.0;
      const cv::Vec3d ink(p[0], p[1], p[2]);
      const auto over = [&](const cv::Vec3d& under) { return a * ink + (1 - a) * under; };
      worst_over_paper = std::max(worst_over_paper, cv::norm(over(paper) - cv::Vec3d(opaque.at<cv::Vec3b>(y, x)), cv::NORM_INF));
      if (gb.mask.at<uchar>(y, x)) {
        EXPECT_EQ(p[3], 255);  // the object is opaque and is the drawing
        EXPECT_EQ(cv::Vec3b(p[0], p[1], p[2]), res.rgb.at<cv::Vec3b>(y, x));
      } else if (!res.coverage.at<uchar>(y, x)) {
        EXPECT_EQ(p[3], 0);
      } else {
        ++band;
        const cv::Vec3b drawn = res.rgb.at<cv::Vec3b>(y, x);
        if (cv::norm(cv::Vec3d(drawn) - paper, cv::NORM_INF) <= 3) {  // the band's paper: gone on white and black
          ++band_paper;
          EXPECT_EQ(p[3], 0) << x << "," << y;
        }
        if (drawn == cv::Vec3b(34, 30, 40)) {  // the outline's ink: the same on white and on black
          ++band_ink;
          EXPECT_GT(a, 0.8);
          EXPECT_LT(cv::norm(over({255, 255, 255}) - cv::Vec3d(drawn), cv::NORM_INF), 40);
          EXPECT_LT(cv::norm(over({0, 0, 0}) - cv::Vec3d(drawn), cv::NORM_INF), 40);
        }
      }
    }
  }
  EXPECT_LE(worst_over_paper, 1.0);  // 8-bit rounding of the ink and the alpha
  EXPECT_GT(band_paper, band / 3);
  EXPECT_GT(band_ink, band / 5);
  // 16 bits: the same image to within the 8-bit output's rounding.
  clear.bit_depth = 16;
  const cv::Mat deep = compose(res, gb.mask, atlas, clear);
  ASSERT_EQ(deep.type(), CV_16UC4);
  cv::Mat down;
  deep.convertTo(down, CV_8UC4, 255.0 / 65535.0);
  EXPECT_LE(cv::norm(down, rgba, cv::NORM_INF), 1);
}

TEST(Compose, ThePaperBackgroundIsTheSampleTextureAroundTheBand) {
  const StyleAtlas atlas = outlined_atlas();
  const GBuffer gb = ellipsoid(150, 130, 74.2, 66.7, 52, 44, 48);
  const Result res = synthesize(atlas, gb, Options{});
  Background paper;
  paper.seed = 5;
  const cv::Mat out = compose(res, gb.mask, atlas, paper);
  const cv::Mat sheet = paper_texture(atlas.paper, out.size(), 5);
  int differ = 0;
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      if (!res.coverage.at<uchar>(y, x)) differ += out.at<cv::Vec3b>(y, x) != sheet.at<cv::Vec3b>(y, x);
      if (gb.mask.at<uchar>(y, x)) {
        EXPECT_EQ(out.at<cv::Vec3b>(y, x), res.rgb.at<cv::Vec3b>(y, x));
      }
    }
  EXPECT_EQ(differ, 0);
  // No sample and no clean corner: the flat colour.
  StyleAtlas bare = atlas;
  bare.paper = cv::Mat();
  bare.surroundings.sectors.assign(72, RimSector{RimKind::Shadow, 0});
  EXPECT_TRUE(paper_sample(bare).empty());
}

// A sheet made once (background_sheet) gives compose()'s bytes for every background, and a sheet of
// another size is refused by name.
TEST(Compose, ASheetMadeOnceGivesTheSameImage) {
  const StyleAtlas atlas = outlined_atlas();
  const GBuffer gb = ellipsoid(150, 130, 74.2, 66.7, 52, 44, 48);
  const Result res = synthesize(atlas, gb, Options{});
  for (const char* spelling : {"paper", "paper-flat", "color:#204060", "transparent"}) {
    Background bg = parse_background(spelling);
    bg.seed = 3;
    const cv::Mat sheet = background_sheet(atlas, bg, res.rgb.size());
    EXPECT_EQ(sheet.empty(), bg.kind == Background::Kind::Transparent) << spelling;
    const cv::Mat once = compose(res, gb.mask, atlas, bg, sheet), fresh = compose(res, gb.mask, atlas, bg);
    EXPECT_EQ(cv::norm(once, fresh, cv::NORM_INF), 0) << spelling;
  }
  Background paper;
  const cv::Mat small = background_sheet(atlas, paper, {40, 30});
  try {
    compose(res, gb.mask, atlas, paper, small);
    ADD_FAILURE() << "a sheet of another size was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sheet size"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ss::synth
