#include "ss/sequence/sequence.hpp"

#include <chrono>
#include <string>

#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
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
  throw_if_cancelled();
  const auto t_frame = Clock::now();
  const std::size_t i = drawn_;
  FrameTimings t;
  if (i > 0 && history_used_) {  // the previous frame's picture, shared: no copy
    history_.rgb = result_.rgb;
    history_.source = result_.source;
    history_.position = result_.position;
    history_.anchor = result_.anchor;
  }
  render::SurfaceMap& here = surfaces_[i % 2];
  const render::SurfaceMap& before = surfaces_[(i + 1) % 2];
  const auto t_render = Clock::now();
  gb_ = GBuffer{};  // dropped first, so that the renderer reuses its buffers
  gb_ = renderer_.render(mesh, camera, synthesis_.band, here);
  t.render = ms_since(t_render);
  const bool has_previous = i > 0 && same_triangles(mesh, *previous_mesh_);
  if (i > 0 && !has_previous) ++triangle_changes_;
  const auto t_motion = Clock::now();
  if (has_previous && to_previous_) render::compute_motion(here, mesh, before, *previous_mesh_, backward_);
  if (has_previous && options_.motion_from_previous) render::compute_motion(before, *previous_mesh_, here, mesh, forward_);
  t.motion = ms_since(t_motion);
  const auto t_synthesis = Clock::now();
  const bool with_history = has_previous && history_used_;
  if (with_history) history_.motion = backward_;  // shares the buffers: no copy
  result_ = synth::synthesize_frame(atlas_, gb_, synthesis_, with_history ? &history_ : nullptr);
  history_.motion = {};  // unshared again: the next frame's motion reuses its buffers
  t.synthesis = ms_since(t_synthesis);
  t.total = ms_since(t_frame);
  previous_mesh_ = &mesh;
  ++drawn_;
  return Frame{i, options, gb_, result_, has_previous && to_previous_ ? &backward_ : nullptr,
               has_previous && options_.motion_from_previous ? &forward_ : nullptr, t, with_history};
}

void render_sequence(render::Renderer& renderer, FrameSource& frames, const StyleAtlas& atlas,
                     const synth::Options& synthesis, const Options& options,
                     const std::function<void(const Frame&)>& sink) {
  Sequencer sequencer(renderer, atlas, synthesis, options);
  const std::size_t n = frames.frame_count();
  for (std::size_t i = 0; i < n; ++i) {
    throw_if_cancelled();
    const auto t_frame = Clock::now();
    const mesh::Mesh& mesh = frames.mesh(i);
    const render::Camera camera = frames.camera(i);
    Frame frame = sequencer.draw(mesh, camera, frames.camera_options(i));
    frame.timings.total = ms_since(t_frame);  // with the source's work for the frame
    sink(frame);
  }
}

}  // namespace ss::sequence
