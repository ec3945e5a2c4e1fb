// ss::sequence: the temporal synthesis against independent frames on a small turntable (the
// warping error along the exact motion), the same bytes twice, the first frame a still's bytes,
// carried sources not copied twice where the surface stretches, frames drawn on several threads, a
// Sequencer driven frame by frame against render_sequence, a change of triangles drawn without
// history, an outline moving with the silhouette, the band held only to the ink at its distance,
// and the refusals of the frame sources.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "ss/core/image.hpp"
#include "ss/core/image_io.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"
#include "ss/sequence/frame_sources.hpp"
#include "ss/sequence/sequence.hpp"
#include "ss/sequence/warping_error.hpp"
#include "ss/synth/synth.hpp"

namespace {

const std::string kData = std::string(SS_SOURCE_DIR) + "/data";

// The tests' style, mesh and camera, loaded once: the bundled pencil style, the bunny, 120 px
// orthographic.
const ss::StyleAtlas& pencil() {
  static const ss::StyleAtlas atlas = ss::load_atlas(kData + "/styles/pencil_hatching.json");
  return atlas;
}
const ss::mesh::Mesh& bunny() {
  static const ss::mesh::Mesh mesh = ss::mesh::load(kData + "/meshes/bunny.obj");
  return mesh;
}
ss::render::CameraOptions small_camera() {
  ss::render::CameraOptions c;
  c.width = c.height = 120;
  c.ortho = true;
  return c;
}

struct Turntable {
  std::vector<cv::Mat> frames;
  double warping_error = 0;  // the mean over the frame pairs
  std::size_t with_initial = 0;  // frames whose Result kept its initial image
};

// A turntable of the bunny in the pencil style: `frames` frames, `degrees` a frame, 120 px.
Turntable turntable(const ss::synth::Options& o, int frames, double degrees, ss::synth::ResultImages images = {}) {
  const ss::StyleAtlas& atlas = pencil();
  const ss::mesh::Mesh& mesh = bunny();
  ss::render::CameraOptions c = small_camera();
  ss::render::Renderer renderer;
  ss::sequence::Orbit orbit(mesh, c, degrees * frames, static_cast<std::size_t>(frames));
  ss::sequence::Options so;
  so.motion_from_previous = true;
  so.images = images;
  Turntable run;
  double sum = 0;
  ss::sequence::render_sequence(renderer, orbit, atlas, o, so, [&](const ss::sequence::Frame& f) {
    if (f.motion_from_previous) {
      sum += ss::sequence::warping_error(run.frames.back(), f.result.rgb, *f.motion_from_previous).mean_squared;
    }
    run.frames.push_back(f.result.rgb.clone());
    if (!f.result.initial.empty()) ++run.with_initial;
  });
  run.warping_error = sum / (frames - 1);
  return run;
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(Sequence, TemporalBeatsIndependentFramesOnTheWarpingError) {
  ss::synth::Options temporal, independent;
  independent.temporal = false;
  const Turntable t = turntable(temporal, 6, 1.0), i = turntable(independent, 6, 1.0);
  std::printf("warping error at 1 degree a frame: temporal %.1f, independent %.1f\n", t.warping_error, i.warping_error);
  EXPECT_LT(t.warping_error, SS_TEMPORAL_SHARE * i.warping_error);
  // The first frame has no history: a still's bytes.
  EXPECT_TRUE(same_bytes(t.frames[0], i.frames[0]));
  // Independent frames are stills.
  const ss::StyleAtlas& atlas = pencil();
  const ss::mesh::Mesh& mesh = bunny();
  ss::render::CameraOptions c = small_camera();
  c.azimuth = 3.0;
  ss::render::Renderer renderer;
  const ss::synth::Result still = ss::synth::synthesize(atlas, renderer.render(mesh, c, independent.band), independent);
  EXPECT_TRUE(same_bytes(still.rgb, i.frames[3]));
}

// The share of horizontally adjacent object pixel pairs that copy one atlas pixel.
double repeated_sources(const cv::Mat& source, const cv::Mat& mask) {
  int pairs = 0, repeated = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 1; x < mask.cols; ++x) {
      if (!mask.at<std::uint8_t>(y, x) || !mask.at<std::uint8_t>(y, x - 1)) continue;
      ++pairs;
      repeated += source.at<cv::Vec2i>(y, x) == source.at<cv::Vec2i>(y, x - 1) ? 1 : 0;
    }
  }
  return pairs ? static_cast<double>(repeated) / pairs : 0.0;
}

// Where the surface stretches on screen, two pixels' carried points round to one atlas pixel; the
// carry steps the second one on rather than copy it twice (which streaks the grain along the
// motion). 12 frames at 4 degrees: 1.2 % of pairs repeat (a still of the same view 0.2 %; copied
// twice, 2.9 %).
TEST(Sequence, CarriedSourcesAreNotCopiedTwiceWhereTheSurfaceStretches) {
  const ss::StyleAtlas& atlas = pencil();
  const ss::mesh::Mesh& mesh = bunny();
  ss::render::CameraOptions c = small_camera();
  ss::render::Renderer renderer;
  const int frames = 12;
  ss::sequence::Orbit orbit(mesh, c, 4.0 * frames, static_cast<std::size_t>(frames));
  const ss::synth::Options o;
  double temporal = -1, still = -1;
  ss::sequence::render_sequence(renderer, orbit, atlas, o, {}, [&](const ss::sequence::Frame& f) {
    if (f.index + 1 != static_cast<std::size_t>(frames)) return;
    temporal = repeated_sources(f.result.source, f.gb.mask);
    still = repeated_sources(ss::synth::synthesize(atlas, f.gb, o).source, f.gb.mask);
  });
  std::printf("repeated sources in frame %d: temporal %.4f, still %.4f\n", frames - 1, temporal, still);
  ASSERT_GE(still, 0.0);
  EXPECT_LT(temporal, 0.016);
}

// An outline moves with the silhouette: the bunny moved 2 px right between two frames, the band
// pixels of the second whose place 2 px left was band in the first (off the object in both) take
// the first frame's source from there, the ink beside the same part of the surface (0.94 of them;
// 0.82 offered only the source the same screen pixel drew). The band guide is off: this is the
// carried candidate's test (the guide's is below).
TEST(Sequence, AnOutlineMovesWithTheSilhouette) {
  const ss::StyleAtlas& atlas = pencil();
  const ss::mesh::Mesh& mesh = bunny();
  const ss::render::Camera camera = ss::render::frame(mesh.bounding_sphere(), small_camera());
  ss::mesh::Mesh moved = mesh;
  for (Eigen::Vector3f& p : moved.positions) p += (camera.right * (2.0 / camera.focal)).cast<float>();
  ss::render::Renderer renderer;
  ss::synth::Options o;
  o.temporal_band_weight = 0;
  ss::sequence::Sequencer sequencer(renderer, atlas, o);
  cv::Mat source, mask, nearest;
  {
    const ss::sequence::Frame first = sequencer.draw(mesh, camera);
    source = first.result.source.clone();
    mask = first.gb.mask.clone();
    nearest = first.gb.nearest.clone();
  }
  const ss::sequence::Frame second = sequencer.draw(moved, camera);
  ASSERT_TRUE(second.with_history);
  int band = 0, followed = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 2; x < mask.cols; ++x) {
      const bool here = !second.gb.mask.at<std::uint8_t>(y, x) && second.gb.nearest.at<cv::Vec2i>(y, x)[0] >= 0;
      const bool there = !mask.at<std::uint8_t>(y, x - 2) && nearest.at<cv::Vec2i>(y, x - 2)[0] >= 0;
      if (!here || !there || mask.at<std::uint8_t>(y, x)) continue;
      ++band;
      followed += second.result.source.at<cv::Vec2i>(y, x) == source.at<cv::Vec2i>(y, x - 2) ? 1 : 0;
    }
  }
  const double share = band ? static_cast<double>(followed) / band : 0.0;
  std::printf("band pixels that kept the source 2 px back: %d of %d (%.3f)\n", followed, band, share);
  EXPECT_GT(band, 500);
  EXPECT_GT(share, 0.9);
}

// The band guide (temporal_band_weight): a band pixel is held to the previous frame's luminance
// only where that frame copied the band at the pixel's distance. On a turntable of 8 frames at 1
// degree it lowers the warping error (123.4 -> 117.0), and the outline keeps its ink: over the
// band pixels within 1.5 px of the silhouette the last frame's mean luminance is that without the
// guide (74.6, the still 72.8). Held to the previous luminance wherever it lay, the outline fades
// toward the paper where the silhouette moves over it (77.6 here; gone in places by frame 29 at 4
// degrees a frame).
TEST(Sequence, TheBandIsHeldOnlyToTheInkAtItsDistance) {
  const ss::StyleAtlas& atlas = pencil();
  const ss::mesh::Mesh& mesh = bunny();
  ss::render::Renderer renderer;
  const int frames = 8;
  double error[2] = {0, 0}, ink[2] = {0, 0}, still_ink = 0;
  for (int guided = 0; guided < 2; ++guided) {
    ss::synth::Options o;
    o.temporal_band_weight = guided ? 1.0 : 0.0;
    ss::sequence::Orbit orbit(mesh, small_camera(), 1.0 * frames, static_cast<std::size_t>(frames));
    ss::sequence::Options so;
    so.motion_from_previous = true;
    cv::Mat previous;
    ss::sequence::render_sequence(renderer, orbit, atlas, o, so, [&](const ss::sequence::Frame& f) {
      if (f.motion_from_previous) {
        error[guided] += ss::sequence::warping_error(previous, f.result.rgb, *f.motion_from_previous).mean_squared / (frames - 1);
      }
      previous = f.result.rgb.clone();
      if (f.index + 1 != static_cast<std::size_t>(frames)) return;
      const cv::Mat still = ss::synth::synthesize(atlas, f.gb, o).rgb;
      double sum = 0, sum_still = 0;
      int count = 0;
      for (int y = 0; y < f.gb.mask.rows; ++y) {
        for (int x = 0; x < f.gb.mask.cols; ++x) {
          if (f.gb.mask.at<std::uint8_t>(y, x) || !(f.gb.band_distance.at<float>(y, x) <= 1.5f)) continue;
          sum += ss::luminance(f.result.rgb.at<cv::Vec3b>(y, x));
          sum_still += ss::luminance(still.at<cv::Vec3b>(y, x));
          ++count;
        }
      }
      ASSERT_GT(count, 100);
      ink[guided] = sum / count;
      still_ink = sum_still / count;
    });
  }
  std::printf("warping error at 1 degree: band guide off %.1f, on %.1f; outline luminance: off %.1f, on %.1f, still %.1f\n",
              error[0], error[1], ink[0], ink[1], still_ink);
  EXPECT_LT(error[1], 0.97 * error[0]);
  EXPECT_LT(std::abs(ink[1] - ink[0]), 1.5);
}

// The second run without the initial images (as analogy_render draws a sequence without --dump):
// the same frames, and no initial image kept.
TEST(Sequence, TheSameSequenceTwiceGivesTheSameBytes) {
  const ss::synth::Options o;
  const Turntable a = turntable(o, 4, 2.0), b = turntable(o, 4, 2.0, {.initial = false});
  ASSERT_EQ(a.frames.size(), 4u);
  ASSERT_EQ(b.frames.size(), 4u);
  for (std::size_t k = 0; k < a.frames.size(); ++k) EXPECT_TRUE(same_bytes(a.frames[k], b.frames[k])) << "frame " << k;
  EXPECT_FALSE(same_bytes(a.frames[1], a.frames[2]));  // the object turns
  EXPECT_EQ(a.with_initial, 4u);
  EXPECT_EQ(b.with_initial, 0u);
}

// Pipelined at 3 and 4 threads, each frame is drawn on 2 and 3: the object's wavefront and the
// silhouette pass's schedule with the temporal unit's carried candidates, kept and fresh copies.
TEST(Sequence, FramesDrawnOnSeveralThreadsGiveTheOneThreadBytes) {
  ss::synth::Options o;
  o.threads = 1;
  const Turntable one = turntable(o, 3, 2.0, {.initial = false});
  for (const int threads : {3, 4}) {
    o.threads = threads;
    const Turntable many = turntable(o, 3, 2.0, {.initial = false});
    ASSERT_EQ(many.frames.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_TRUE(same_bytes(one.frames[k], many.frames[k])) << threads << " threads, frame " << k;
    }
  }
}

TEST(Sequence, ASequencerDrivenFrameByFrameGivesRenderSequencesBytes) {
  ss::synth::Options o;
  const Turntable whole = turntable(o, 4, 2.0);
  const ss::StyleAtlas& atlas = pencil();
  const ss::mesh::Mesh& mesh = bunny();
  ss::render::CameraOptions c = small_camera();
  ss::sequence::Orbit orbit(mesh, c, 8.0, 4);
  ss::render::Renderer renderer;
  ss::sequence::Sequencer sequencer(renderer, atlas, o);
  for (std::size_t k = 0; k < 4; ++k) {
    const ss::sequence::Frame f = sequencer.draw(orbit.mesh(k), orbit.camera(k));
    EXPECT_EQ(f.with_history, k > 0);
    EXPECT_TRUE(same_bytes(f.result.rgb, whole.frames[k])) << "frame " << k;
  }
  EXPECT_EQ(sequencer.frames_drawn(), 4u);
  EXPECT_EQ(sequencer.triangle_changes(), 0u);
}

TEST(Sequence, AFrameWithOtherTrianglesIsDrawnWithoutHistory) {
  const ss::StyleAtlas& atlas = pencil();
  const ss::mesh::Mesh& mesh = bunny();
  ss::mesh::Mesh fewer = mesh;  // one triangle less: no exact motion to the previous frame
  fewer.triangles.pop_back();
  ss::render::CameraOptions c;
  c.width = c.height = 64;
  const ss::render::Camera camera = ss::render::frame(mesh.bounding_sphere(), c);
  ss::render::Renderer renderer;
  const ss::synth::Options o;
  ss::sequence::Sequencer sequencer(renderer, atlas, o);
  sequencer.draw(mesh, camera);
  const ss::sequence::Frame f = sequencer.draw(fewer, camera);
  EXPECT_FALSE(f.with_history);
  EXPECT_EQ(f.motion_to_previous, nullptr);
  EXPECT_EQ(sequencer.triangle_changes(), 1u);
  const ss::synth::Result still = ss::synth::synthesize(atlas, renderer.render(fewer, camera, o.band), o);
  EXPECT_TRUE(same_bytes(still.rgb, f.result.rgb));
  EXPECT_TRUE(sequencer.draw(fewer, camera).with_history);  // the same triangles again
}

TEST(Sequence, RefusesNoFramesAndAFullSearch) {
  const ss::mesh::Mesh& mesh = bunny();
  EXPECT_THROW(ss::sequence::Orbit(mesh, {}, 10, 0), std::invalid_argument);
  ss::render::CameraOptions c;
  c.width = c.height = 32;
  ss::sequence::Orbit orbit(mesh, c, 10, 2);
  ss::render::Renderer renderer;
  ss::synth::Options o;
  o.search = ss::synth::Search::FullFlann;
  const ss::StyleAtlas& atlas = pencil();
  int frames = 0;
  EXPECT_THROW(ss::sequence::render_sequence(renderer, orbit, atlas, o, {}, [&](const ss::sequence::Frame&) { ++frames; }),
               std::invalid_argument);
  EXPECT_EQ(frames, 0);
  EXPECT_THROW(ss::sequence::Sequencer(renderer, atlas, o), std::invalid_argument);
}

}  // namespace
