// Sequences: the frames of a turntable, a camera path or a deforming mesh rendered in order
// through one renderer and drawn by the temporal synthesis, each frame taking the previous one's
// history (ss::synth::synthesize_frame). analogy_render --frames and the Python ss.render_sequence
// both run render_sequence, so they give the same bytes. render_sequence is a loop over a
// Sequencer, the per-frame step a host program (the Blender add-on, ss.SequenceRenderer) drives
// itself when it makes each frame's mesh and camera as it goes.
//
//   ss::render::Renderer renderer;
//   ss::sequence::Orbit orbit(mesh, camera, 360.0, 48);   // frame i at azimuth + i * 360 / 48
//   ss::sequence::render_sequence(renderer, orbit, atlas, ss::synth::Options{}, {}, [&](const ss::sequence::Frame& f) {
//     ss::write_image(pattern.path(f.index), f.result.rgb);
//   });
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/motion/motion.hpp"
#include "ss/render/camera.hpp"
#include "ss/render/renderer.hpp"
#include "ss/render/surface.hpp"
#include "ss/synth/options.hpp"
#include "ss/synth/synth.hpp"

namespace ss::sequence {

// Where a sequence's frames come from: how many, and each frame's mesh and camera. Frames are asked
// for in order, 0 first; the mesh of the latest frame asked for and the one before it must stay
// valid until the next is asked for (the motion between them reads both). A mesh sequence gives the
// same triangles in every frame, other positions. Frame sources: frame_sources.hpp.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::size_t frame_count() const = 0;
  virtual const mesh::Mesh& mesh(std::size_t index) = 0;
  // The camera as options (what --stats records) and placed (framing what it should frame).
  virtual render::CameraOptions camera_options(std::size_t index) const = 0;
  virtual render::Camera camera(std::size_t index) = 0;
};

struct Options {
  // Also give each frame (but the first) the previous frame's motion to it, for the warping error
  // (Frame::motion_from_previous). The motion to the previous frame is computed when the temporal
  // synthesis uses it (search coherent, temporal on) or when `motion_to_previous` asks for it.
  bool motion_from_previous = false;
  bool motion_to_previous = false;
  // What each frame's synth::Result keeps besides its output (the default: the initial image too;
  // without it the coherent search skips the lit sphere, which nothing else reads).
  synth::ResultImages images;
};

// Wall time of one frame's stages, ms.
struct FrameTimings {
  double render = 0;     // the G-buffer and surface map
  double motion = 0;     // the exact motion to (and from) the previous frame
  double synthesis = 0;  // the whole synthesis call (its stages are in Result)
  double total = 0;      // the three, with the frame's setup (render_sequence: with the source's work; its parts ran beside other frames')
};

// What render_sequence hands over for each frame; valid during the call only.
struct Frame {
  std::size_t index;
  render::CameraOptions camera;
  const GBuffer& gb;
  const synth::Result& result;
  const motion::MotionField* motion_to_previous;    // this frame's pixels to the previous frame; null when not computed
  const motion::MotionField* motion_from_previous;  // the previous frame's pixels to this one; null when not asked for
  FrameTimings timings;
  // Drawn with the previous frame's history. False for the first frame, with the temporal mode
  // off, and where the mesh's triangles differ from the previous frame's (no exact motion).
  bool with_history;
};

// One frame after another: renders each frame's mesh with `renderer`, computes the exact motion to
// the previous frame and draws it by synth::synthesize_frame with the previous frame's history,
// keeping the surface maps, the G-buffer, the result and the history from frame to frame. Where a
// frame's mesh has other triangles than the previous frame's (a host's modifier that changes the
// face count), there is no exact motion: that frame is drawn without history and without the
// motions, and counted (triangle_changes). The constructor throws what render_sequence
// throws for bad options; draw throws what the renderer and the synthesis throw.
class Sequencer {
 public:
  Sequencer(render::Renderer& renderer, const StyleAtlas& atlas, const synth::Options& synthesis,
            const Options& options = {});
  Sequencer(const Sequencer&) = delete;
  Sequencer& operator=(const Sequencer&) = delete;

  // Draws the next frame. `mesh` must stay valid until the next draw (the motion reads it); the
  // Frame's views are valid until then too. `options` is only handed back in Frame::camera.
  Frame draw(const mesh::Mesh& mesh, const render::Camera& camera, const render::CameraOptions& options = {});

  // draw() in its two halves, for render_sequence's pipeline: render() makes the next frame's
  // G-buffer, surface map and motions (the renderer's work), synthesize() draws the frame render()
  // made last (the synthesis). render() of frame t + 1 may run on another thread while
  // synthesize() draws frame t, and while the Frame of t is in use: each frame has its own slot
  // (G-buffer, surface map, motions), two in turn. render() throws std::logic_error when a frame
  // it made is still to be drawn and a second would take its slot; the same bytes as draw().
  void render(const mesh::Mesh& mesh, const render::Camera& camera, const render::CameraOptions& options = {});
  Frame synthesize();

  std::size_t frames_drawn() const { return drawn_; }
  // Frames whose triangles differ from the previous frame's (drawn without history).
  std::size_t triangle_changes() const { return triangle_changes_; }

 private:
  // What render() leaves for synthesize(): one frame's G-buffer and surface map, its motions to
  // and from the frame before, and its timings so far.
  struct Slot {
    render::SurfaceMap surface;
    GBuffer gb;
    motion::MotionField backward, forward;
    render::CameraOptions camera;
    FrameTimings timings;
    bool has_previous = false;
  };

  render::Renderer& renderer_;
  const StyleAtlas& atlas_;
  synth::Options synthesis_;
  Options options_;
  bool history_used_, to_previous_;
  // Two slots, the frame being drawn's and the next's (or the previous one's), in turn (the renderer
  // reuses a map's buffers); one result and one history.
  Slot slots_[2];
  synth::FrameHistory history_;
  synth::Result result_;
  const mesh::Mesh* previous_mesh_ = nullptr;  // the mesh of the frame render() made last
  // render() of frame t + 1 runs beside synthesize() of frame t: both read the two counts.
  std::atomic<std::size_t> rendered_{0}, drawn_{0};
  std::size_t triangle_changes_ = 0;
};

// Renders `frames`' frames in order with `renderer` and draws each from `atlas` with
// synth::synthesize_frame (a Sequencer), the previous frame's history given when the synthesis uses it; calls
// `sink` after each frame. Pipelined when synthesis.threads allows more than one thread
// (ss::launch_policy): frame t + 1's mesh, camera, G-buffer and motion are made on a thread of
// their own while frame t is drawn (on the other threads - 1, at least one) and handed to `sink`;
// at 1 they are made after the hand-over, on the calling thread, which is then the only one (the
// same bytes either way, and as a Sequencer driven frame by frame); `frames` is called one call at
// a time. Throws what the renderer and the synthesis throw (ss::Cancelled on a
// cancel request, between and inside frames) and std::invalid_argument for bad options (a full-*
// search: a sequence is drawn by the coherent, targeted or envmap search); `sink`'s exceptions
// pass through.
void render_sequence(render::Renderer& renderer, FrameSource& frames, const StyleAtlas& atlas,
                     const synth::Options& synthesis, const Options& options,
                     const std::function<void(const Frame&)>& sink);

// Whether the synthesis with these options reads the previous frame's history.
bool uses_history(const synth::Options& synthesis);

}  // namespace ss::sequence
