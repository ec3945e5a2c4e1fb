// A drawn sphere sits on something (issue 20). Procedural styles know exactly what they drew, so:
//  * a sphere with a cast shadow (and a table's edge, a backdrop) gives a bunny whose band is no
//    darker than the one the same style without them gives, where forgetting the surroundings
//    copies the shadow in;
//  * the calibration's reading of a procedural "scan" agrees with the classification it was
//    drawn with;
//  * inner contours: a line on the far side where one part hides another (two overlapping
//    spheres, the torus knot), none across smooth surfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ss/calib/calib.hpp"
#include "ss/core/core.hpp"
#include "ss/mesh/generate.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/metrics/compare.hpp"
#include "ss/metrics/region.hpp"
#include "ss/metrics/tone.hpp"
#include "ss/procedural/procedural.hpp"
#include "ss/render/renderer.hpp"
#include "ss/synth/synth.hpp"

namespace ss {
namespace {

namespace sp = ss::procedural;
const std::string kMeshes = std::string(SS_SOURCE_DIR) + "/data/meshes/";

const GBuffer& bunny() {
  static const GBuffer gb = [] {
    render::CameraOptions cam;
    cam.width = cam.height = 200;
    return render::Renderer().render(mesh::load(kMeshes + "bunny.obj"), cam, 10);
  }();
  return gb;
}

double band_darkening(const StyleAtlas& atlas, const sp::StyleOptions& style, const GBuffer& gb) {
  const cv::Mat truth = sp::draw(gb, style);
  const synth::Result res = synth::synthesize(atlas, gb, synth::Options{});
  return metrics::darkening(res.rgb, truth, metrics::band_region(gb));
}

TEST(Drawings, ASphereWithACastShadowGivesABunnyWhoseBandHoldsNoShadow) {
  for (const auto kind : {sp::StyleKind::Grain, sp::StyleKind::Outlined}) {
    SCOPED_TRACE(std::string(sp::to_string(kind)));
    sp::StyleOptions style = sp::default_options(kind);
    style.seed = 1;
    sp::SurroundOptions around;
    around.shadow = 0.8;
    around.table_edge = 0.8;
    const double plain = band_darkening(sp::make_atlas(style, 160, 16), style, bunny());
    StyleAtlas shadowed = sp::make_atlas(style, around, 160, 16);
    const double with = band_darkening(shadowed, style, bunny());
    shadowed.surroundings = {};
    const double forgotten = band_darkening(shadowed, style, bunny());
    std::printf("%s band darkening: plain %.3f, shadowed %.3f, forgotten %.3f\n", std::string(sp::to_string(kind)).c_str(),
                plain, with, forgotten);
    EXPECT_LT(with, 1.5 * plain + 0.25);
    EXPECT_GT(forgotten, 3 * (1.5 * plain + 0.25));  // the shadow, when it is copied
  }
}

TEST(Drawings, TheCalibrationReadsWhatAProceduralScanWasDrawnWith) {
  const int size = 400;
  const double radius = 120;
  const GBuffer sphere = sp::sphere_gbuffer(size, radius, 40);
  const double centre = (size - 1) / 2.0;
  struct Case {
    sp::StyleKind kind;
    sp::SurroundOptions around;
  };
  sp::SurroundOptions shadow_table, backdrop;
  shadow_table.shadow = 0.8;
  shadow_table.table_edge = 0.8;
  backdrop.backdrop = 0.45;
  backdrop.shadow = 0.7;
  backdrop.shadow_angle = 300;
  for (const Case& c : {Case{sp::StyleKind::Outlined, shadow_table}, Case{sp::StyleKind::Hatching, shadow_table},
                        Case{sp::StyleKind::Outlined, backdrop}}) {
    sp::StyleOptions style = sp::default_options(c.kind);
    style.seed = 2;
    style.outline_px = 3.0;
    cv::Mat scan = sp::draw(sphere, style);
    // The band the silhouette pass reads, 16 atlas px, in the scan's px.
    const int reach = static_cast<int>(std::ceil(16 * radius / 128));
    const Surroundings truth = sp::draw_surroundings(scan, sphere, {centre, centre}, radius, style, c.around, reach);
    const calib::SurroundingsReport read = calib::classify_surroundings(scan, calib::Ellipse::circle(centre, centre, radius), 256);
    int agree = 0, missed_deep = 0, outlines = 0, outline_ok = 0;
    for (int i = 0; i < truth.size(); ++i) {
      agree += truth.clean(i) == read.surroundings.clean(i);
      const bool deep = !truth.clean(i) && !truth.clean((i + 1) % 72) && !truth.clean((i + 71) % 72);
      missed_deep += deep && read.surroundings.clean(i);
      if (truth.sectors[i].kind == RimKind::Outline && read.surroundings.clean(i)) {
        ++outlines;
        const RimSector& r = read.surroundings.sectors[i];
        outline_ok += r.kind == RimKind::Outline && std::abs(r.outline_px - 3.0 * 128 / radius) < 1.5;
      }
    }
    EXPECT_GE(agree, 0.9 * 72) << agree;
    EXPECT_EQ(missed_deep, 0);
    if (style.has_outline()) {
      EXPECT_GE(outline_ok, 0.9 * outlines) << outline_ok << " of " << outlines;
    }
    EXPECT_LT(cv::norm(cv::Vec3d(read.paper_colour) - cv::Vec3d(style.paper)), 12);
    ASSERT_FALSE(read.paper.empty());
  }
}

// The inner band's pixels and how much darker (an outlined style's ink) they are with inner contours
// than without; the outputs must differ nowhere else.
struct InnerLine {
  int pixels = 0;
  double darker = 0;  // mean luminance drop over the inner band's first 2 px (the outline's ink)
  int elsewhere = 0;  // pixels that differ outside it
};

InnerLine inner_line(const GBuffer& gb) {
  sp::StyleOptions style = sp::default_options(sp::StyleKind::Outlined);
  style.seed = 1;
  const StyleAtlas atlas = sp::make_atlas(style, 160, 16);
  synth::Options on, off;  // on: the default, auto, which draws them for an outlined style
  off.inner_contours = ss::synth::InnerContours::Off;
  const synth::Result a = synth::synthesize(atlas, gb, on), b = synth::synthesize(atlas, gb, off);
  InnerBandOptions io;
  io.depth_px = on.inner_depth;
  io.band = on.inner_band;
  const InnerBand ib = compute_inner_band(gb, io);
  InnerLine line;
  int inked = 0;
  for (int y = 0; y < gb.mask.rows; ++y) {
    for (int x = 0; x < gb.mask.cols; ++x) {
      const bool differs = a.rgb.at<cv::Vec3b>(y, x) != b.rgb.at<cv::Vec3b>(y, x);
      if (!ib.in_band(x, y)) {
        line.elsewhere += differs;
        continue;
      }
      ++line.pixels;
      if (ib.distance.at<float>(y, x) > 2) continue;
      line.darker += luminance(b.rgb.at<cv::Vec3b>(y, x)) - luminance(a.rgb.at<cv::Vec3b>(y, x));
      ++inked;
    }
  }
  if (inked) line.darker /= inked;
  return line;
}

TEST(Drawings, InnerContoursWhereOnePartHidesAnotherAndNoneOnSmoothSurfaces) {
  sp::TargetOptions two;  // two overlapping spheres, a hard union: the left one in front
  two.shape = sp::Shape::Blob;
  two.width = 200;
  two.height = 160;
  two.spheres = {{-35, 0, 40, 50}, {40, 5, -20, 55}};
  two.smoothness = 0;
  render::CameraOptions cam;
  cam.width = 160;
  cam.height = 130;
  render::Renderer renderer;
  const GBuffer knot = renderer.render(mesh::load(kMeshes + "torus_knot.obj"), cam, 10);
  for (const auto& [name, gb] : {std::pair<std::string, GBuffer>{"two spheres", sp::analytic_target(two)}, {"torus knot", knot}}) {
    SCOPED_TRACE(name);
    const InnerLine line = inner_line(gb);
    std::printf("%s: %d inner band px, %.1f levels darker\n", name.c_str(), line.pixels, line.darker);
    EXPECT_GT(line.pixels, 100);
    EXPECT_GT(line.darker, 40);  // the rim's ink
    EXPECT_EQ(line.elsewhere, 0);
  }
  // Smooth surfaces: a sphere, a torus facing the viewer, an icosphere mesh.
  sp::TargetOptions torus;
  torus.shape = sp::Shape::Torus;
  torus.width = torus.height = 180;
  torus.radius = 55;
  torus.minor_radius = 25;
  sp::TargetOptions ball;
  ball.width = ball.height = 160;
  ball.radius = 70;
  const GBuffer ico = renderer.render(mesh::build(mesh::icosphere(4)), cam, 10);
  for (const auto& [name, gb] : {std::pair<std::string, GBuffer>{"sphere", sp::analytic_target(ball)},
                                 {"torus", sp::analytic_target(torus)}, {"icosphere", ico}}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(cv::countNonZero(compute_inner_band(gb).edges), 0);
  }
}

// Auto inner contours: drawn where the style's rim carries ink (every kind with its outline), not
// where the rim meets bare paper (every kind without), whether the atlas's surroundings are known
// (a procedural sphere with a cast shadow classifies its sectors) or read from the atlas itself.
TEST(Drawings, AutoInnerContoursWhereTheRimCarriesInkAndNotOnBarePaper) {
  synth::Options o, on, off;
  on.inner_contours = synth::InnerContours::On;
  off.inner_contours = synth::InnerContours::Off;
  sp::SurroundOptions around;
  around.shadow = 0.8;
  for (const auto kind : {sp::StyleKind::Grain, sp::StyleKind::Hatching, sp::StyleKind::Stipple,
                          sp::StyleKind::Watercolor, sp::StyleKind::Outlined}) {
    for (const bool outline : {false, true}) {
      sp::StyleOptions style = sp::default_options(kind);
      style.seed = 1;
      style.outline = outline;
      for (const bool known : {false, true}) {
        SCOPED_TRACE(std::string(sp::to_string(kind)) + (outline ? " outlined" : "") + (known ? ", surroundings" : ""));
        const StyleAtlas atlas = known ? sp::make_atlas(style, around, 160, 16) : sp::make_atlas(style, 160, 16);
        ASSERT_EQ(atlas.surroundings.known(), known);
        const RimInk ink = rim_ink(atlas, 3.5);
        std::printf("%s%s%s: contrast %.1f, outline share %.2f\n", std::string(sp::to_string(kind)).c_str(),
                    outline ? " outlined" : "", known ? ", surroundings" : "", ink.contrast, ink.outline_share);
        EXPECT_EQ(synth::draws_inner_contours(atlas, o), style.has_outline());
        EXPECT_TRUE(synth::draws_inner_contours(atlas, on));
        EXPECT_FALSE(synth::draws_inner_contours(atlas, off));
      }
    }
  }
}

}  // namespace
}  // namespace ss
