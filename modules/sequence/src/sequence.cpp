#include "ss/sequence/sequence.hpp"

#include <algorithm>
#include <chrono>
#include <future>
#include <stdexcept>
#include <string>

#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/row_bands.hpp"
#include "ss/render/motion.hpp"

namespace ss::sequence {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// What compute_motion needs of two frames' meshes.
bool same_triangles(const mesh::Mesh& a, const mesh::Mesh& b) {
  return a.positions.size() == b.positions.size() && a.triangles == b.triangles;
}

}  // namespace

bool uses_history(const synth::Options& o) { return o.search == synth::Search::Coherent && o.temporal; }

Sequencer::Sequencer(render::Renderer& renderer, const StyleAtlas& atlas, const synth::Options& synthesis,
                     const Options& options)
    : renderer_(renderer), atlas_(atlas), synthesis_(synthesis), options_(options) {
  synthesis_.check();
  if (synthesis_.search == synth::Search::FullFlann || synthesis_.search == synth::Search::FullExact) {
    fail_arg("search", std::string(synth::to_string(synthesis_.search)), "coherent, targeted or envmap for a sequence");
  }
  history_used_ = uses_history(synthesis_);
  to_previous_ = history_used_ || options_.motion_to_previous;
}

Frame Sequencer::draw(const mesh::Mesh& mesh, const render::Camera& camera, const render::CameraOptions& options) {
  render(mesh, camera, options);
  return synthesize();
}

void Sequencer::render(const mesh::Mesh& mesh, const render::Camera& camera, const render::CameraOptions& options) {
  throw_if_cancelled();
  const auto t_frame = Clock::now();
  const std::size_t i = rendered_;
  if (i > drawn_ + 1) throw std::logic_error("Sequencer::render: two frames ahead of synthesize()");
  Slot& here = slots_[i % 2];
  const Slot& before = slots_[(i + 1) % 2];
  FrameTimings& t = here.timings;
  t = {};
  here.camera = options;
  const auto t_render = Clock::now();
  here.gb = GBuffer{};  // dropped first, so that the renderer reuses its buffers
  here.gb = renderer_.render(mesh, camera, synthesis_.band, here.surface);
  synth::prepare(here.gb, atlas_, synthesis_);  // the inner band, here on the renderer's side of the pipeline
  t.render = ms_since(t_render);
  here.has_previous = i > 0 && same_triangles(mesh, *previous_mesh_);
  const auto t_motion = Clock::now();
  if (here.has_previous && to_previous_) {
    render::compute_motion(here.surface, mesh, before.surface, *previous_mesh_, here.backward);
  }
  if (here.has_previous && options_.motion_from_previous) {
    render::compute_motion(before.surface, *previous_mesh_, here.surface, mesh, here.forward);
  }
  t.motion = ms_since(t_motion);
  t.total = ms_since(t_frame);
  previous_mesh_ = &mesh;
  ++rendered_;
}

Frame Sequencer::synthesize() {
  throw_if_cancelled();
  const auto t_frame = Clock::now();
  const std::size_t i = drawn_;
  check_arg(i < rendered_.load(), "sequence", "synthesize() before render()", "render() of each frame first");
  Slot& here = slots_[i % 2];
  FrameTimings t = here.timings;
  if (i > 0 && !here.has_previous) ++triangle_changes_;
  if (i > 0 && history_used_) {  // the previous frame's picture, shared: no copy
    history_.rgb = result_.rgb;
    history_.source = result_.source;
    history_.position = result_.position;
    history_.anchor = result_.anchor;
  }
  const auto t_synthesis = Clock::now();
  const bool with_history = here.has_previous && history_used_;
  if (with_history) history_.motion = here.backward;  // shares the buffers: no copy
  result_ = synth::synthesize_frame(atlas_, here.gb, synthesis_, with_history ? &history_ : nullptr, options_.images);
  history_.motion = {};  // unshared again: the motion's next computation reuses its buffers
  t.synthesis = ms_since(t_synthesis);
  t.total += ms_since(t_frame);
  ++drawn_;
  return Frame{i, here.camera, here.gb, result_, here.has_previous && to_previous_ ? &here.backward : nullptr,
               here.has_previous && options_.motion_from_previous ? &here.forward : nullptr, t, with_history};
}

void render_sequence(render::Renderer& renderer, FrameSource& frames, const StyleAtlas& atlas,
                     const synth::Options& synthesis, const Options& options,
                     const std::function<void(const Frame&)>& sink) {
  // Pipelined (above one thread), the render of the next frame takes one of the threads and the
  // synthesis the others: on 2 cores, a synthesis on both stalled wherever the render or the
  // writer took a core from one of its halves (the wavefront waits for the row above).
  const int threads = thread_count(synthesis.threads);
  synth::Options drawing = synthesis;
  drawing.threads = std::max(1, threads - 1);
  Sequencer sequencer(renderer, atlas, drawing, options);
  const std::size_t n = frames.frame_count();
  // The frame source's and the renderer's part of frame i: its mesh, camera, G-buffer and motion.
  const auto render_frame = [&](std::size_t i) {
    throw_if_cancelled();
    const auto t_frame = Clock::now();
    const mesh::Mesh& mesh = frames.mesh(i);
    const render::Camera camera = frames.camera(i);
    sequencer.render(mesh, camera, frames.camera_options(i));
    return ms_since(t_frame);
  };
  double rendered_ms = n > 0 ? render_frame(0) : 0.0;  // frame i's part, with the source's work for it
  // With more than one thread, frame i + 1 is rendered on a thread of its own while frame i is
  // drawn and handed over, and joined before the next frame is drawn (and on the way out when the
  // drawing or the sink throws); with one, it is rendered after the hand-over, on this thread.
  const std::launch beside = launch_policy(threads);
  for (std::size_t i = 0; i < n; ++i) {
    std::future<double> next;
    if (i + 1 < n) next = std::async(beside, render_frame, i + 1);
    const auto t_frame = Clock::now();
    Frame frame = sequencer.synthesize();
    frame.timings.total = rendered_ms + ms_since(t_frame);  // its two parts, which ran beside others
    sink(frame);
    if (next.valid()) rendered_ms = next.get();  // rethrows the renderer's error
  }
}

}  // namespace ss::sequence
