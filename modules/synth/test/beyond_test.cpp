// The coherent mode's gains on procedural styles with ground truth (synth README, "Beyond the
// paper"): on a target larger than the atlas sphere, the share of the texture-statistics gap
// between the lit-sphere image and the floor (the style drawn again with another seed) that the
// mode closes, its tone error against the lit sphere's, and its seams against the paper preset's.
// A smaller scene than beyond_eval's 800x800 (same magnification, 2.25x) keeps the test quick.
#include <cstdint>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "ss/metrics/compare.hpp"
#include "ss/metrics/source_map.hpp"
#include "ss/procedural/procedural.hpp"
#include "ss/synth/synth.hpp"

namespace {

namespace sp = ss::procedural;
namespace sm = ss::metrics;
using ss::synth::Options;
using ss::synth::Search;

struct Outcome {
  double gap_paper, gap_coherent, tone_ratio, seam_paper, seam_coherent;
};

// 320 px scene, the sphere 2.25 x the atlas sphere, as 250 px from the 256 px atlas.
sp::TargetOptions large_sphere() {
  sp::TargetOptions t;
  t.width = t.height = 320;
  t.radius = 125;
  return t;
}

Outcome run(sp::StyleKind kind, const sp::TargetOptions& t = large_sphere(), int atlas_size = 128,
            const Options& coherent = Options{}) {
  sp::StyleOptions so = sp::default_options(kind);
  so.seed = 1;
  const ss::StyleAtlas atlas = sp::make_atlas(so, atlas_size, 8);  // 128: radius 55.5
  const ss::GBuffer gb = sp::analytic_target(t);
  const cv::Mat truth = sp::draw(gb, so);
  sp::StyleOptions fo = so;
  fo.seed = 2;
  const cv::Mat domain = sm::atlas_domain(atlas);
  const double tex_floor = sm::compare(sp::draw(gb, fo), truth, gb).object.band_energy_distance;
  Options lo;
  lo.search = Search::Envmap;
  const sm::Scores lit = sm::compare(ss::synth::synthesize(atlas, gb, lo).rgb, truth, gb);
  // The truth has no inner contours (where the torus hides itself): these figures are the sweep's.
  Options paper = ss::synth::preset("paper"), mode = coherent;
  paper.inner_contours = mode.inner_contours = ss::synth::InnerContours::Off;
  const ss::synth::Result pr = ss::synth::synthesize(atlas, gb, paper);
  const ss::synth::Result cr = ss::synth::synthesize(atlas, gb, mode);  // by default the default mode
  const sm::Scores ps = sm::compare(pr.rgb, truth, gb, pr.source, domain);
  const sm::Scores cs = sm::compare(cr.rgb, truth, gb, cr.source, domain);
  const double span = lit.object.band_energy_distance - tex_floor;
  Outcome o{(lit.object.band_energy_distance - ps.object.band_energy_distance) / span,
            (lit.object.band_energy_distance - cs.object.band_energy_distance) / span,
            cs.object.tone_error / lit.object.tone_error, ps.object.source->seam_contrast,
            cs.object.source->seam_contrast};
  std::printf("%s: gap closed paper %.3f coherent %.3f; tone / lit %.3f; seam contrast paper %.3f coherent %.3f\n",
              std::string(sp::to_string(kind)).c_str(), o.gap_paper, o.gap_coherent, o.tone_ratio, o.seam_paper,
              o.seam_coherent);
  return o;
}

TEST(Beyond, CoherentClosesMostOfTheHatchingGap) {
  const Outcome o = run(sp::StyleKind::Hatching);
  // measured 0.818; the rim anchor costs this 128 px atlas's hatching some strokes in the
  // outermost px
  EXPECT_GT(o.gap_coherent, 0.78);
  EXPECT_GT(o.gap_coherent, o.gap_paper + 0.2);
  EXPECT_LT(o.tone_ratio, 1.2);
  EXPECT_LE(o.seam_coherent, o.seam_paper);
}

TEST(Beyond, CoherentClosesMostOfTheStippleGap) {
  const Outcome o = run(sp::StyleKind::Stipple);
  EXPECT_GT(o.gap_coherent, 0.84);  // measured 0.870
  EXPECT_GT(o.gap_coherent, o.gap_paper + 0.2);
  EXPECT_LT(o.tone_ratio, 1.2);
  EXPECT_LE(o.seam_coherent, o.seam_paper);
}

// A torus smaller than the atlas sphere (as beyond_eval --shape torus --size 160, but the atlas's
// margin is 8 px here, 16 there, so the figures differ a little: grain 4.72 / 1.18 here, 4.71 /
// 1.14 there): its normals sweep
// the atlas 1.5 to 5 atlas px per px, faster than a copied chunk, so without the tone shift
// (shift_speed) the chunks carry other normals' tones (grain 4.7x the lit sphere's tone error).
sp::TargetOptions small_torus() {
  sp::TargetOptions t;
  t.shape = sp::Shape::Torus;
  t.width = t.height = 160;
  t.radius = 50;
  t.minor_radius = 20;
  t.rotation = {60, 0, 20};
  return t;
}

TEST(Beyond, CoherentKeepsTheToneOnATargetSmallerThanTheAtlas) {
  const Outcome grain = run(sp::StyleKind::Grain, small_torus(), 256);
  EXPECT_LT(grain.tone_ratio, 1.25);  // measured 1.191
  const Outcome outlined = run(sp::StyleKind::Outlined, small_torus(), 256);
  EXPECT_LT(outlined.tone_ratio, 1.25);  // measured 1.134
  Options off;  // the tone balance alone holds some of it: 2.09 without the ramp, 7.3 without both
  off.shift_speed = 0;
  EXPECT_GT(run(sp::StyleKind::Grain, small_torus(), 256, off).tone_ratio, 1.4);  // measured 2.093
  off.tone_balance = 0;
  EXPECT_GT(run(sp::StyleKind::Grain, small_torus(), 256, off).tone_ratio, 3.0);
}

// In scan-line order a chunk grows right and down from where it starts, and on a target larger
// than the atlas sphere its source runs ahead of c_q (1 atlas px per px against 0.43): its tone
// drifts one way (darker, toward this light's shadow side). The tone balance takes the finished
// box's mean drift off the next pixel's target; with it, and the tone read at the normal's own place
// (tone_inset 1), grain's and hatching's tone errors fall (grain's texture: below).
TEST(Beyond, CoherentsToneBalanceTakesBackTheChunksDrift) {
  Options on;
  on.rim_anchor = 0;  // every window at c_q, so that the drift taken back is the chunks' alone
  Options off = on;
  off.tone_balance = 0;
  off.tone_inset = off.inset;
  const Outcome without = run(sp::StyleKind::Grain, large_sphere(), 128, off);
  const Outcome with = run(sp::StyleKind::Grain, large_sphere(), 128, on);
  EXPECT_LT(with.tone_ratio, without.tone_ratio - 0.1);  // measured 0.941 against 1.523
  EXPECT_LT(with.tone_ratio, 1.0);
  // Grain's texture gap is not closed at this scale (128 px atlas) either way (0.05 without, -1.0
  // with): its fine grain is too weak in both; beyond_eval's 800 px scene from the 256 px atlas
  // closes it (0.95 without, 0.83 with).
  // Hatching keeps its texture (its gap is asserted above with the defaults).
  const Outcome h = run(sp::StyleKind::Hatching, large_sphere(), 128, off);
  EXPECT_LT(run(sp::StyleKind::Hatching, large_sphere(), 128, on).tone_ratio, h.tone_ratio);  // 0.765 against 0.809
}

TEST(Beyond, TheDefaultIsTheCoherentModeAndThePaperAPreset) {
  const Options paper = ss::synth::preset("paper");
  EXPECT_EQ(paper.search, Search::Targeted);
  EXPECT_EQ(paper.window, 5);
  EXPECT_EQ(paper.patch, 5);
  EXPECT_EQ(Options{}.search, Search::Coherent);
  EXPECT_EQ(ss::synth::preset("coherent").search, Search::Coherent);
  EXPECT_EQ(ss::synth::preset("coherent").window, Options{}.window);
  EXPECT_THROW(ss::synth::preset("fast"), std::invalid_argument);
}

}  // namespace

namespace {

// ss::synth::prepare makes ahead what a call reads of the atlas alone (its tables, kept for the
// next calls) and of the G-buffer alone (its inner band): the same bytes as a call that makes them
// itself, on a tilted torus that hides part of itself (an inner band to draw), in both searches.
TEST(Beyond, PreparedAtlasAndGBufferGiveTheSameBytes) {
  sp::StyleOptions so = sp::default_options(sp::StyleKind::Outlined);
  so.seed = 2;
  const ss::StyleAtlas atlas = sp::make_atlas(so, 128, 8);
  // Two other atlases, prepared after the first, push its tables out of the kept ones (two are
  // kept), so that the unprepared call below makes its own instead of reading the prepared ones.
  std::vector<ss::StyleAtlas> others;
  for (std::uint64_t seed : {3u, 4u}) {
    so.seed = seed;
    others.push_back(sp::make_atlas(so, 128, 8));
  }
  const ss::GBuffer plain = sp::analytic_target(small_torus());
  for (const char* preset : {"coherent", "paper"}) {
    const Options o = ss::synth::preset(preset);
    ss::GBuffer prepared = plain;
    ss::synth::prepare(prepared, atlas, o);
    ASSERT_TRUE(prepared.inner != nullptr) << preset;  // an outlined style: its rim carries ink
    ss::synth::prepare(atlas, o);
    const ss::synth::Result read = ss::synth::synthesize(atlas, prepared, o);
    for (const ss::StyleAtlas& other : others) ss::synth::prepare(other, o);
    const ss::synth::Result made = ss::synth::synthesize(atlas, plain, o);
    EXPECT_EQ(cv::norm(made.rgb, read.rgb, cv::NORM_INF), 0) << preset;
    EXPECT_EQ(cv::norm(made.initial, read.initial, cv::NORM_INF), 0) << preset;
    EXPECT_EQ(made.band_pixels, read.band_pixels) << preset;
  }
  // Under auto a style whose rim meets bare paper draws no inner contours (nothing is made for it,
  // and the bytes are off's), an outlined one draws them (on's bytes).
  sp::StyleOptions bare_style = sp::default_options(sp::StyleKind::Watercolor);
  bare_style.seed = 2;
  const ss::StyleAtlas bare = sp::make_atlas(bare_style, 128, 8);
  ss::GBuffer unprepared = plain;
  Options automatic = ss::synth::preset("coherent");
  ss::synth::prepare(unprepared, bare, automatic);
  EXPECT_EQ(unprepared.inner, nullptr);
  const auto drawn = [&](const ss::StyleAtlas& a, ss::synth::InnerContours inner) {
    Options o = automatic;
    o.inner_contours = inner;
    return ss::synth::synthesize(a, plain, o).rgb;
  };
  using ss::synth::InnerContours;
  EXPECT_EQ(cv::norm(drawn(bare, InnerContours::Auto), drawn(bare, InnerContours::Off), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(drawn(bare, InnerContours::On), drawn(bare, InnerContours::Off), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(drawn(atlas, InnerContours::Auto), drawn(atlas, InnerContours::On), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(drawn(atlas, InnerContours::Off), drawn(atlas, InnerContours::On), cv::NORM_INF), 0);
  // An inner band made with other options is not read: the call makes its own.
  Options other = ss::synth::preset("coherent");
  ss::GBuffer stale = plain;
  ss::synth::prepare(stale, atlas, other);
  other.inner_band = 2;
  EXPECT_EQ(cv::norm(ss::synth::synthesize(atlas, stale, other).rgb, ss::synth::synthesize(atlas, plain, other).rgb,
                     cv::NORM_INF), 0);
}

}  // namespace
