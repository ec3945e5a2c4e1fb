#include "ss/sequence/sequence.hpp"

#include <chrono>
#include <string>
#include <optional>
#include <utility>

#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/surface.hpp"
#include "ss/synth/synth.hpp"

namespace ss::sequence {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

}  // namespace

bool uses_history(const synth::Options& o) { return o.search == synth::Search::Coherent && o.temporal; }

void render_sequence(render::Renderer& renderer, FrameSource& frames, const StyleAtlas& atlas,
                     const synth::Options& synthesis, const Options& options,
                     const std::function<void(const Frame&)>& sink) {
  synthesis.check();
  if (synthesis.search == synth::Search::FullFlann || synthesis.search == synth::Search::FullExact) {
    fail_arg("search", std::string(synth::to_string(synthesis.search)), "coherent, targeted or envmap for a sequence");
  }
  const bool history_used = uses_history(synthesis);
  const bool to_previous = history_used || options.motion_to_previous;
  // Two surface maps, the current frame's and the previous one's, swapped each frame (the renderer
  // reuses a map's buffers); one G-buffer and one history.
  render::SurfaceMap surfaces[2];
  motion::MotionField backward, forward;
  synth::FrameHistory history;
  GBuffer gb;
  const mesh::Mesh* previous_mesh = nullptr;
  const std::size_t n = frames.frame_count();
  for (std::size_t i = 0; i < n; ++i) {
    throw_if_cancelled();
    const auto t_frame = Clock::now();
    FrameTimings t;
    render::SurfaceMap& here = surfaces[i % 2];
    const render::SurfaceMap& before = surfaces[(i + 1) % 2];
    const mesh::Mesh& mesh = frames.mesh(i);
    const render::Camera camera = frames.camera(i);
    const auto t_render = Clock::now();
    gb = GBuffer{};  // dropped first, so that the renderer reuses its buffers
    gb = renderer.render(mesh, camera, synthesis.band, here);
    t.render = ms_since(t_render);
    const bool has_previous = i > 0;
    const auto t_motion = Clock::now();
    if (has_previous && to_previous) render::compute_motion(here, mesh, before, *previous_mesh, backward);
    if (has_previous && options.motion_from_previous) render::compute_motion(before, *previous_mesh, here, mesh, forward);
    t.motion = ms_since(t_motion);
    const auto t_synthesis = Clock::now();
    const bool with_history = has_previous && history_used;
    if (with_history) history.motion = backward;  // shares the buffers: no copy
    synth::Result result = synth::synthesize_frame(atlas, gb, synthesis, with_history ? &history : nullptr);
    history.motion = {};  // unshared again: the next frame's motion reuses its buffers
    t.synthesis = ms_since(t_synthesis);
    t.total = ms_since(t_frame);
    sink(Frame{i, frames.camera_options(i), gb, result, has_previous && to_previous ? &backward : nullptr,
               has_previous && options.motion_from_previous ? &forward : nullptr, t});
    if (history_used) {
      history.rgb = result.rgb;
      history.source = result.source;
      history.position = result.position;
      history.anchor = result.anchor;
    }
    previous_mesh = &mesh;
  }
}

}  // namespace ss::sequence
