// The turntable export: the session's mesh turned through the request's degrees by the sequence
// pipeline analogy_render --frames --orbit runs (ss::sequence::render_sequence), so the frames are
// the CLI's, and written as an H.264 MP4 in the session's folder.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "http_error.hpp"
#include "session.hpp"
#include "ss/core/file_io.hpp"
#include "ss/sequence/frame_sources.hpp"
#include "ss/sequence/sequence.hpp"
#include "ss/synth/compose.hpp"
#include "ss/video/video.hpp"

namespace ss::studio {

namespace {

using Clock = std::chrono::steady_clock;

void check_request(const TurntableRequest& t, int max_frames) {
  if (t.frames < 1 || t.frames > max_frames) {
    throw HttpError(400, "turntable frames = " + std::to_string(t.frames) + ": expected 1 to " +
                             std::to_string(max_frames));
  }
  if (!std::isfinite(t.degrees) || std::abs(t.degrees) > 3600) {
    throw HttpError(400, "turntable degrees = " + std::to_string(t.degrees) + ": expected -3600 to 3600");
  }
  try {
    ss::video::VideoOptions{.fps = t.fps}.check();
  } catch (const std::invalid_argument& e) {
    throw HttpError(400, std::string("turntable ") + e.what());
  }
}

}  // namespace

TurntableExport Session::export_turntable(const RenderSettings& settings, const TurntableRequest& request) {
  check_open();
  check_request(request, limits_.turntable_frames);
  check_size(settings.camera);
  if (settings.synth.search == ss::synth::Search::FullFlann || settings.synth.search == ss::synth::Search::FullExact) {
    throw HttpError(400, "turntable: a full-image search is for stills; pick the coherent, targeted or envmap search");
  }
  const View view = snapshot(settings.load);
  const auto started = Clock::now();

  // Like the full searches: one worker kept free for the previews of every tab.
  GatePass long_pass(gates_.full_search);
  GatePass pass(gates_.any);
  check_open();
  const auto report = [&](int done, bool running) {
    std::lock_guard lock(progress_mutex_);
    turntable_ = {running, done, request.frames};
  };
  report(0, true);
  try {
    const std::filesystem::path file = folder_ / "turntable.mp4";
    ss::video::VideoWriter video(file.string(), {.fps = request.fps});
    ss::sequence::Orbit orbit(*view.mesh, settings.camera, request.degrees, static_cast<std::size_t>(request.frames));
    ss::render::Renderer renderer;  // the export's own context: the previews keep theirs meanwhile
    const ss::synth::Background background = paper(settings.synth.seed);  // as the PNG export
    const cv::Mat under = sheet(view.atlas, {settings.camera.width, settings.camera.height}, settings.synth.seed);
    ss::sequence::render_sequence(renderer, orbit, *view.atlas, settings.synth, {},
                                  [&](const ss::sequence::Frame& f) {
                                    if (closed_) throw Superseded();
                                    video.write(ss::synth::compose(f.result, f.gb.mask, *view.atlas, background, under));
                                    report(static_cast<int>(f.index) + 1, true);
                                  });
    video.finish();
    TurntableExport out;
    out.mp4 = ss::read_file(file.string(), "turntable");
    std::filesystem::remove(file);
    out.frames = request.frames;
    out.width = settings.camera.width;
    out.height = settings.camera.height;
    out.ms = std::chrono::duration<double, std::milli>(Clock::now() - started).count();
    report(request.frames, false);
    return out;
  } catch (const std::invalid_argument& e) {  // options the sequence refuses
    report(0, false);
    throw HttpError(400, std::string("turntable: ") + e.what());
  } catch (...) {
    report(0, false);
    throw;
  }
}

}  // namespace ss::studio
