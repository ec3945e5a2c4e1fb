#include "ss/procedural/style.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ss/core/image.hpp"
#include "ss/core/lit_sphere.hpp"

namespace ss::procedural {
namespace {

using ::testing::HasSubstr;

const std::vector<StyleKind> kAllKinds{StyleKind::Grain, StyleKind::Hatching, StyleKind::Stipple,
                                       StyleKind::Watercolor, StyleKind::Outlined};

std::string message_of(const StyleOptions& o) {
  try {
    o.check();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ProceduralStyle, OptionsRefuseNonsense) {
  EXPECT_EQ(message_of(StyleOptions{}), "");
  const auto refused = [](auto edit, const char* field) {
    StyleOptions o;
    edit(o);
    EXPECT_THAT(message_of(o), HasSubstr(field)) << field;
  };
  refused([](StyleOptions& o) { o.light = {0, 0, 0}; }, "light");
  refused([](StyleOptions& o) { o.light = {std::nan(""), 0, 1}; }, "light");
  refused([](StyleOptions& o) { o.toon_levels = 1; }, "toon_levels");
  refused([](StyleOptions& o) { o.ambient = -0.1; }, "ambient");
  refused([](StyleOptions& o) { o.scale = 0; }, "scale");
  refused([](StyleOptions& o) { o.hatch_spacing = 1; }, "hatch_spacing");
  refused([](StyleOptions& o) { o.hatch_jitter = 6; }, "hatch_jitter");  // more than the spacing
  refused([](StyleOptions& o) { o.hatch_width = 0; }, "hatch_width");
  refused([](StyleOptions& o) { o.cross_threshold = 1.5; }, "cross_threshold");
  refused([](StyleOptions& o) { o.dot_radius = 5; }, "dot_radius");   // larger than the cell
  refused([](StyleOptions& o) { o.outline_px = 0; }, "outline_px");
  refused([](StyleOptions& o) { o.granulation = HUGE_VAL; }, "granulation");
  EXPECT_THROW(make_atlas(StyleOptions{}, 256, 130), std::invalid_argument);
  EXPECT_THROW(sphere_gbuffer(0, 10), std::invalid_argument);
}

TEST(ProceduralStyle, NamesRoundTripAndUnknownNamesAreRefused) {
  for (StyleKind k : kAllKinds) EXPECT_EQ(parse_style_kind(to_string(k)), k);
  EXPECT_EQ(parse_style_kind("watercolour"), StyleKind::Watercolor);
  EXPECT_EQ(parse_shading("toon"), Shading::Toon);
  try {
    parse_style_kind("crayon");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("kind = 'crayon'"));
    EXPECT_THAT(e.what(), HasSubstr("hatching"));
  }
  EXPECT_EQ(to_json(default_options(StyleKind::Stipple))["kind"], "stipple");
}

TEST(ProceduralStyle, SameSeedSameBytesOtherSeedOtherTextureSameTone) {
  const GBuffer gb = sphere_gbuffer(160, 64, 12);
  const int object = cv::countNonZero(gb.mask);
  for (StyleKind k : kAllKinds) {
    StyleOptions o = default_options(k);
    o.seed = 7;
    const cv::Mat a = draw(gb, o), b = draw(gb, o);
    ASSERT_EQ(a.type(), CV_8UC3);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << to_string(k);
    o.seed = 8;
    const cv::Mat c = draw(gb, o);
    cv::Mat diff;
    cv::absdiff(a, c, diff);
    cv::Mat differs = luminance(diff) > 2.0f;
    EXPECT_GT(cv::countNonZero(differs & gb.mask), object / 5) << to_string(k);
    // The floor: another seed is the same style, so the mean tone barely moves.
    EXPECT_NEAR(cv::mean(luminance(a), gb.mask)[0], cv::mean(luminance(c), gb.mask)[0], 3.0) << to_string(k);
  }
}

TEST(ProceduralStyle, ToneFollowsTheLight) {
  const GBuffer gb = sphere_gbuffer(200, 90, 12);
  for (StyleKind k : kAllKinds) {
    for (const cv::Vec3d& light : {cv::Vec3d(-0.5, 0.5, 0.7), cv::Vec3d(0.6, -0.3, 0.7)}) {
      StyleOptions o = default_options(k);
      o.light = light;
      const cv::Mat y = luminance(draw(gb, o));
      const cv::Vec3d l = light / cv::norm(light);
      double lit = 0, dark = 0;
      int nl = 0, nd = 0;
      for (int r = 0; r < gb.mask.rows; ++r)
        for (int c = 0; c < gb.mask.cols; ++c) {
          if (!gb.mask.at<std::uint8_t>(r, c)) continue;
          const cv::Vec3f n = gb.normals.at<cv::Vec3f>(r, c);
          const double d = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
          if (d > 0.75) lit += y.at<float>(r, c), ++nl;
          if (d < 0.0) dark += y.at<float>(r, c), ++nd;
        }
      ASSERT_GT(nl, 500);
      ASSERT_GT(nd, 500);
      EXPECT_GT(lit / nl - dark / nd, 60.0) << to_string(k) << " light " << light;
    }
  }
}

TEST(ProceduralStyle, ToonShadingHasExactlyItsLevels) {
  const GBuffer gb = sphere_gbuffer(120, 50, 4);
  StyleOptions o;
  o.shading = Shading::Toon;
  o.toon_levels = 4;
  o.ambient = 0.2;
  const cv::Mat t = tone(gb, o);
  std::vector<float> seen;
  for (int r = 0; r < t.rows; ++r)
    for (int c = 0; c < t.cols; ++c)
      if (gb.mask.at<std::uint8_t>(r, c)) {
        const float v = t.at<float>(r, c);
        if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
      }
  std::sort(seen.begin(), seen.end());
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_NEAR(seen.front(), 0.2, 1e-6);
  EXPECT_NEAR(seen.back(), 1.0, 1e-6);
  EXPECT_NEAR(seen[1], 0.2 + 0.8 / 3, 1e-6);
}

// Pixels of the object whose n.l lies in [lo, hi] and whose 17x17 surroundings are all object.
cv::Mat tone_region(const GBuffer& gb, const StyleOptions& o, double lo, double hi) {
  const cv::Vec3d l = o.light / cv::norm(o.light);
  cv::Mat eroded;
  cv::erode(gb.mask, eroded, cv::getStructuringElement(cv::MORPH_RECT, {17, 17}));
  cv::Mat region(gb.mask.size(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < gb.mask.rows; ++r)
    for (int c = 0; c < gb.mask.cols; ++c) {
      if (!eroded.at<std::uint8_t>(r, c)) continue;
      const cv::Vec3f n = gb.normals.at<cv::Vec3f>(r, c);
      const double d = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
      if (d >= lo && d <= hi) region.at<std::uint8_t>(r, c) = 255;
    }
  return region;
}

cv::Mat high_pass(const cv::Mat& rgb) {
  cv::Mat y = luminance(rgb), low;
  cv::GaussianBlur(y, low, {0, 0}, 6.0);
  return y - low;
}

// Normalised autocorrelation of the high-passed luminance at vertical lag `lag`, over the region.
double vertical_autocorrelation(const cv::Mat& hp, const cv::Mat& region, int lag) {
  double sxy = 0, sxx = 0, syy = 0;
  for (int r = 0; r + lag < hp.rows; ++r)
    for (int c = 0; c < hp.cols; ++c) {
      if (!region.at<std::uint8_t>(r, c) || !region.at<std::uint8_t>(r + lag, c)) continue;
      const double a = hp.at<float>(r, c), b = hp.at<float>(r + lag, c);
      sxy += a * b, sxx += a * a, syy += b * b;
    }
  return sxy / std::sqrt(sxx * syy);
}

// Share of the high-frequency energy in each octave band (DoG of sigma 0.5-1, 1-2, 2-4 px; the
// first `bands` of them).
std::vector<double> band_energy_profile(const cv::Mat& rgb, const cv::Mat& region, int bands = 3) {
  const cv::Mat y = luminance(rgb);
  std::vector<double> e;
  double total = 0;
  cv::Mat prev = y.clone();
  cv::GaussianBlur(y, prev, {0, 0}, 0.5);
  for (double s : {1.0, 2.0, 4.0}) {
    if (static_cast<int>(e.size()) == bands) break;
    cv::Mat next;
    cv::GaussianBlur(y, next, {0, 0}, s);
    cv::Mat band = prev - next;
    const double m = cv::mean(band.mul(band), region)[0];
    e.push_back(m);
    total += m;
    prev = next;
  }
  for (double& v : e) v /= total;
  return e;
}

TEST(ProceduralStyle, HatchSpacingKeepsItsPixelSizeOnALargerTarget) {
  StyleOptions o = default_options(StyleKind::Hatching);
  o.hatch_angle = 0;  // horizontal strokes: the spacing is a vertical lag
  o.hatch_spacing = 6;
  o.cross_hatch = false;
  o.light = {1, 0, 0.25};  // the left half is in shade, where every stroke is drawn
  const StyleAtlas atlas = make_atlas(o, 256, 16);
  const GBuffer small = sphere_gbuffer(256, atlas.radius, 10);
  const GBuffer large = sphere_gbuffer(800, 380, 10);
  const cv::Mat rs = tone_region(small, o, -0.7, -0.1), rl = tone_region(large, o, -0.7, -0.1);
  ASSERT_GT(cv::countNonZero(rs), 3000);
  const cv::Mat hs = high_pass(draw(small, o)), hl = high_pass(draw(large, o));
  const cv::Mat lit = high_pass(lit_sphere(atlas, large, 1.0, o.paper));
  const double s6 = vertical_autocorrelation(hs, rs, 6), l6 = vertical_autocorrelation(hl, rl, 6);
  const double s3 = vertical_autocorrelation(hs, rs, 3), l3 = vertical_autocorrelation(hl, rl, 3);
  const double lit6 = vertical_autocorrelation(lit, rl, 6);
  std::printf("hatch autocorrelation lag 6 / 3: small %.3f / %.3f, large %.3f / %.3f, lit sphere %.3f\n", s6, s3, l6, l3, lit6);
  EXPECT_GT(s6, 0.25);
  EXPECT_LT(s3, s6 - 0.3);  // half a period away: anti-correlated
  EXPECT_NEAR(s6, l6, 0.1);
  EXPECT_NEAR(s3, l3, 0.1);
  // The lit-sphere image magnifies the strokes about 2x: the measure sees that.
  EXPECT_GT(std::abs(lit6 - l6), 0.3) << "lit " << lit6 << " truth " << l6;
}

TEST(ProceduralStyle, ScaleMultipliesTheStrokeSpacing) {
  StyleOptions o = default_options(StyleKind::Hatching);
  o.hatch_angle = 0;
  o.hatch_spacing = 6;
  o.cross_hatch = false;
  o.light = {1, 0, 0.25};
  const GBuffer gb = sphere_gbuffer(600, 280, 10);
  const cv::Mat region = tone_region(gb, o, -0.7, -0.1);
  const cv::Mat one = high_pass(draw(gb, o));
  o.scale = 2;
  const cv::Mat two = high_pass(draw(gb, o));
  const double c1 = vertical_autocorrelation(one, region, 6);
  EXPECT_NEAR(vertical_autocorrelation(two, region, 12), c1, 0.12);
  EXPECT_LT(vertical_autocorrelation(two, region, 6), c1 - 0.4);  // half a period at scale 2
}

TEST(ProceduralStyle, TextureBandEnergyKeepsItsPixelScaleOnALargerTarget) {
  for (StyleKind k : {StyleKind::Grain, StyleKind::Stipple, StyleKind::Watercolor, StyleKind::Hatching}) {
    StyleOptions o = default_options(k);
    o.light = {0, 0, 1};
    const StyleAtlas atlas = make_atlas(o, 256, 16);
    const GBuffer small = sphere_gbuffer(256, atlas.radius, 10);
    const GBuffer large = sphere_gbuffer(800, 380, 10);
    const cv::Mat rs = tone_region(small, o, 0.45, 0.8), rl = tone_region(large, o, 0.45, 0.8);
    // A wash's layer borders are tone features, sharp in pixels but (like any curve of equal tone)
    // fewer per area on a larger object; its texture proper is the granulation at 1-2 px.
    const int bands = k == StyleKind::Watercolor ? 2 : 3;
    const auto ps = band_energy_profile(draw(small, o), rs, bands);
    const auto pl = band_energy_profile(draw(large, o), rl, bands);
    const auto pm = band_energy_profile(lit_sphere(atlas, large, 1.0, o.paper), rl, bands);
    double d_truth = 0, d_lit = 0;
    for (int i = 0; i < bands; ++i) d_truth += std::abs(ps[i] - pl[i]), d_lit += std::abs(pm[i] - pl[i]);
    std::printf("%s band-energy profile distance: small vs large %.3f, lit sphere vs large %.3f\n",
                std::string(to_string(k)).c_str(), d_truth, d_lit);
    EXPECT_LT(d_truth, 0.08) << to_string(k) << ": " << ps[0] << " " << ps[1] << " vs " << pl[0] << " " << pl[1];
    EXPECT_GT(d_lit, 3 * d_truth + 0.05) << to_string(k) << ": lit " << pm[0] << " " << pm[1];
  }
}

// Coverage of ink in the band as a function of the distance to the object.
TEST(ProceduralStyle, OutlineFillsTheBandJustOutsideTheSilhouette) {
  const GBuffer gb = sphere_gbuffer(220, 90, 10);
  const auto mean_width = [&](double outline_px, bool outline, std::vector<double>* by_distance) {
    StyleOptions o = default_options(StyleKind::Grain);
    o.outline = outline;
    o.outline_px = outline_px;
    const cv::Mat y = luminance(draw(gb, o));
    const double paper = luminance(o.paper), ink = luminance(o.ink);
    std::vector<double> sum(12, 0), count(12, 0);
    double area = 0;
    for (int r = 0; r < y.rows; ++r)
      for (int c = 0; c < y.cols; ++c) {
        const float bd = gb.band_distance.at<float>(r, c);
        if (!(bd > 0) || !std::isfinite(bd)) continue;
        const double cover = std::clamp((paper - y.at<float>(r, c)) / (paper - ink), 0.0, 1.0);
        area += cover;
        sum[static_cast<int>(std::round(bd))] += cover;
        count[static_cast<int>(std::round(bd))] += 1;
      }
    if (by_distance)
      for (int i = 0; i < 12; ++i) by_distance->push_back(count[i] ? sum[i] / count[i] : 0);
    return area / (2 * std::numbers::pi * 90.0);
  };
  std::vector<double> cov;
  const double w25 = mean_width(2.5, true, &cov);
  EXPECT_GT(cov[1], 0.8);                        // next to the object: ink
  EXPECT_GT(cov[2], 0.6);
  EXPECT_LT(cov[4], 0.05);                       // beyond the outline: paper
  for (int i = 5; i <= 10; ++i) EXPECT_LT(cov[i], 0.05) << i;
  EXPECT_NEAR(w25, 2.5, 0.7);
  EXPECT_NEAR(mean_width(4.5, true, nullptr) - w25, 2.0, 0.4);
  EXPECT_LT(mean_width(2.5, false, nullptr), 0.1);  // no outline: the band is paper
  // The outlined kind draws it whatever the flag says.
  StyleOptions o = default_options(StyleKind::Outlined);
  EXPECT_TRUE(o.has_outline());
  // A band too narrow for the outline is refused.
  const GBuffer narrow = sphere_gbuffer(100, 40, 3);
  EXPECT_THROW(draw(narrow, o), std::invalid_argument);
}

TEST(ProceduralStyle, AtlasIsTheStyleOnTheExactSphere) {
  const StyleOptions o = default_options(StyleKind::Watercolor);
  const StyleAtlas a = make_atlas(o, 256, 16);
  EXPECT_EQ(a.rgb.size(), cv::Size(256, 256));
  EXPECT_DOUBLE_EQ(a.center.x, 127.5);
  EXPECT_DOUBLE_EQ(a.center.y, 127.5);
  EXPECT_DOUBLE_EQ(a.radius, 111.5);
  EXPECT_EQ(a.margin, 16);
  EXPECT_EQ(a.background, o.paper);
  EXPECT_NO_THROW(a.check());
  EXPECT_EQ(cv::norm(a.rgb, draw(sphere_gbuffer(256, 111.5, 16), o), cv::NORM_INF), 0.0);
  // The disc is drawn (pigment), the corners are paper.
  EXPECT_LT(luminance(a.rgb.at<cv::Vec3b>(128, 128)), luminance(o.paper) - 20);
  EXPECT_NEAR(luminance(a.rgb.at<cv::Vec3b>(2, 2)), luminance(o.paper), 20);
}

}  // namespace
}  // namespace ss::procedural

namespace ss::procedural {
namespace {

TEST(ProceduralStyle, OptionsSurviveJsonAndBadJsonIsRefused) {
  StyleOptions o = default_options(StyleKind::Stipple);
  o.seed = 12345678901234ull;
  o.light = {0.1, -0.2, 0.9};
  o.shading = Shading::Toon;
  o.paper = {1, 2, 3};
  o.dot_radius = 1.7;
  o.outline = true;
  const StyleOptions back = style_options_from_json(to_json(o));
  EXPECT_EQ(to_json(back), to_json(o));
  EXPECT_EQ(back.seed, o.seed);
  EXPECT_THROW(style_options_from_json({{"kind", "stipple"}, {"dot_radius", "big"}}), std::invalid_argument);
  EXPECT_THROW(style_options_from_json({{"kind", "stipple"}, {"dot_size", 1}}), std::invalid_argument);
  EXPECT_THROW(style_options_from_json({{"ink", {0, 0, 300}}}), std::invalid_argument);
  EXPECT_THROW(style_options_from_json({{"scale", 100}}), std::invalid_argument);
}

// The bundled styles are what scripts/make_data.sh says: redrawing them from the options stored in
// their JSON gives the same pixels.
TEST(ProceduralStyle, BundledStylesAreReproducibleFromTheirJson) {
  int checked = 0;
  for (const char* name : {"pencil_hatching", "watercolor_wash", "ink_stipple", "toon_grain_outlined"}) {
    const std::string path = std::string(SS_SOURCE_DIR) + "/data/styles/" + name + ".json";
    const StyleAtlas stored = load_atlas(path);
    const StyleOptions o = style_options_from_json(load_atlas_json(path)["procedural"]);
    const StyleAtlas again = make_atlas(o, stored.rgb.cols, stored.margin);
    EXPECT_EQ(cv::norm(stored.rgb, again.rgb, cv::NORM_INF), 0.0) << name;
    EXPECT_DOUBLE_EQ(stored.radius, again.radius) << name;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

}  // namespace
}  // namespace ss::procedural
