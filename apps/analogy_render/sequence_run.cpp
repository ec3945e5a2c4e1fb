#include "sequence_run.hpp"

#include <chrono>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "ss/core/core.hpp"
#include "ss/core/fields_json.hpp"
#include "ss/core/frame_pattern.hpp"
#include "ss/core/progress_bar.hpp"
#include "ss/core/row_bands.hpp"
#include "ss/mesh/sequence.hpp"
#include "ss/render/camera_fields.hpp"
#include "ss/render/camera_path.hpp"
#include "ss/sequence/frame_sources.hpp"
#include "ss/video/video.hpp"
#include "dump.hpp"
#include "ss/motion/motion.hpp"
#include "stats.hpp"

namespace ss::apps {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// What the flags name: the mesh (or meshes) and the frame source over them.
struct Source {
  std::optional<ss::mesh::Mesh> mesh;
  std::optional<ss::mesh::MeshSequence> meshes;
  std::unique_ptr<ss::sequence::FrameSource> frames;
  std::string what;  // "orbit", "camera path", "mesh sequence"
};

Source open_source(const AnalogyRenderArgs& a) {
  const SequenceArgs& q = a.sequence;
  Source s;
  if (!q.mesh_sequence.empty()) {
    ss::mesh::SequenceOptions so;
    so.frames = q.frames;
    s.meshes = ss::mesh::MeshSequence::load(q.mesh_sequence, so, a.load);
    s.frames = std::make_unique<ss::sequence::MeshFrames>(*s.meshes, a.camera);
    s.what = "mesh sequence";
    return s;
  }
  s.mesh = ss::mesh::load(a.meshes.front(), a.load);
  if (!q.camera_path.empty()) {
    const ss::render::CameraPath path = ss::render::load_camera_path(q.camera_path);
    const int count = q.frames ? q.frames : ss::render::frame_count(path, q.video_options.fps);
    try {
      s.frames = std::make_unique<ss::sequence::PathFrames>(*s.mesh, path, a.camera, static_cast<std::size_t>(count),
                                                            q.video_options.fps);
    } catch (const std::invalid_argument& e) {  // a keyframe that does not fit the flags' camera
      ss::fail_input("camera path", q.camera_path, e.what());
    }
    s.what = "camera path";
    return s;
  }
  s.frames = std::make_unique<ss::sequence::Orbit>(*s.mesh, a.camera, q.orbit, static_cast<std::size_t>(q.frames));
  s.what = "orbit";
  return s;
}

}  // namespace

void run_sequence(const AnalogyRenderArgs& a, const ss::StyleAtlas& atlas, const std::string& style_how,
                  double style_ms) {
  namespace sf = ss::fields;
  const SequenceArgs& q = a.sequence;
  // Above one thread (--threads), the sheet and each frame's write run beside the frames' drawing,
  // and the renderer (its context and shaders, some 30 ms) is made beside the mesh's load; at 1
  // each runs on this thread when it is waited for, which is then the process's only one.
  const std::launch beside = ss::launch_policy(a.synth.threads);
  const auto t_load = Clock::now();
  // One context and one set of buffers for every frame. A mesh's error comes first, as on one
  // thread: the renderer is waited for on the way out, and its error dropped.
  std::future<ss::render::Renderer> renderer_ahead = std::async(beside, [] { return ss::render::Renderer(); });
  Source source = open_source(a);
  const double load_ms = ms_since(t_load) + style_ms;
  ss::throw_if_cancelled();
  const ss::FramePattern pattern(a.out, "--out");
  const std::optional<ss::FramePattern> dumps =
      a.dump.empty() ? std::nullopt : std::optional<ss::FramePattern>(std::in_place, a.dump, "--dump");
  const std::size_t n = source.frames->frame_count();

  std::optional<ss::video::VideoWriter> video;
  if (!q.video.empty()) video.emplace(q.video, q.video_options);
  ss::FrameProgressBar bar(static_cast<int>(n), a.quiet);
  ss::render::Renderer renderer = renderer_ahead.get();
  nlohmann::json frames = nlohmann::json::array();
  std::vector<double> write_ms(n, 0.0);  // each frame's write, on the writer thread
  std::vector<std::string> files;
  // The background's sheet, made once (the paper texture is most of composing's time), from the
  // start, at the first frame's size: every frame's, unless it says otherwise.
  const bool with_sheet = a.background.kind != ss::synth::Background::Kind::Transparent;
  const ss::render::CameraOptions first = source.frames->camera_options(0);
  const cv::Size sheet_size(first.width, first.height);
  std::future<cv::Mat> sheet_ahead;
  if (with_sheet && n > 0) {
    sheet_ahead = std::async(beside, [&atlas, &a, sheet_size] {
      return ss::synth::background_sheet(atlas, a.background, sheet_size);
    });
  }
  cv::Mat sheet;
  // Frame t is written (its image, then its video frame) while frame t + 1 is drawn (at one thread:
  // when frame t + 1 is handed over); frame t + 1's write waits for it, so the files and the video
  // stay in order. Declared after the video and the sheet: on an exception the write under way
  // finishes before they go.
  std::future<void> writing;
  const auto wait_for_write = [&writing] {
    if (writing.valid()) writing.get();  // rethrows the writer's error
  };
  const auto t_start = Clock::now();
  ss::sequence::Options sequence_options;
  sequence_options.motion_to_previous = sequence_options.motion_from_previous = dumps.has_value();
  sequence_options.images.initial = dumps.has_value();  // envmap.png, the dump's alone
  double first_ms = 0;  // the first frame's hand-over, from the start: the pipeline's own start
  ss::sequence::render_sequence(renderer, *source.frames, atlas, a.synth, sequence_options, [&](const ss::sequence::Frame& f) {
    const auto t_wait = Clock::now();
    if (f.index == 0) first_ms = ms_since(t_start);
    if (dumps) {  // this frame's maps and its motion to the previous frame; the previous frame's to this one
      const std::string folder = dumps->path(static_cast<long long>(f.index));
      for (std::string& file : write_dump(folder, f.gb, f.result)) files.push_back(std::move(file));
      const auto write_motion = [&files](const std::string& path, const ss::motion::MotionField* field) {
        if (!field) return;  // the first frame, or triangles that changed: no exact motion
        ss::motion::write_motion(path, *field);
        files.push_back(path);
      };
      write_motion(folder + "/" + kMotionPreviousFile, f.motion_to_previous);
      if (f.index > 0) {
        write_motion(dumps->path(static_cast<long long>(f.index) - 1) + "/" + kMotionNextFile, f.motion_from_previous);
      }
    }
    const std::string path = pattern.path(static_cast<long long>(f.index));
    wait_for_write();
    files.push_back(path);
    // Composed on the writer's thread too, off the synthesis's (the pipeline's longest): it holds
    // the frame's picture, coverage and mask (shared, not copied: the next frame's synthesis and
    // render make their own), and waits for the sheet at the first frame. compose() makes a new image.
    ss::synth::Result drawn;
    drawn.rgb = f.result.rgb;
    drawn.coverage = f.result.coverage;
    writing = std::async(beside, [&, drawn = std::move(drawn), mask = f.gb.mask, path, i = f.index] {
      const auto t_write = Clock::now();
      if (sheet.empty() && with_sheet) {
        sheet = sheet_ahead.get();
        if (sheet.size() != drawn.rgb.size()) sheet = ss::synth::background_sheet(atlas, a.background, drawn.rgb.size());
      }
      // On the writer's own thread (one): the render and the synthesis have the others.
      const cv::Mat image = ss::synth::compose(drawn, mask, atlas, a.background, sheet, 1);
      ss::write_image(path, image);
      if (video) video->write(image);
      write_ms[i] = ms_since(t_write);
    });
    // On one thread the write runs now, so that a frame handed over is on disk before the next one
    // is drawn (a Ctrl-C or an error in the next frame would otherwise drop it unwritten).
    if (beside == std::launch::deferred) wait_for_write();
    const double waited_ms = ms_since(t_wait);
    frames.push_back({{"index", f.index},
                      {"out", path},
                      {"camera", sf::to_json(ss::render::camera_fields(), f.camera, ss::render::kCameraGroup)},
                      {"pixels", {{"object", f.result.object_pixels}, {"band", f.result.band_pixels},
                                  {"kept", f.result.kept_pixels}}},
                      {"timings_ms", {{"render", f.timings.render}, {"motion", f.timings.motion},
                                      {"synthesis", f.timings.synthesis}, {"total", f.timings.total + waited_ms}}}});
    bar.update(static_cast<int>(f.index) + 1);
  });
  wait_for_write();
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i]["timings_ms"]["write"] = write_ms[i];
  if (video) {
    video->finish();
    files.push_back(q.video);
  }
  const double frames_ms = ms_since(t_start);
  if (!a.stats.empty()) {
    nlohmann::json p = sf::to_json(ss::synth::option_fields(), a.synth, ss::synth::kSearchGroup);
    p["coherent"] = sf::to_json(ss::synth::option_fields(), a.synth, ss::synth::kCoherentGroup);
    p["sequence"] = sf::to_json(ss::synth::option_fields(), a.synth, ss::synth::kTemporalGroup);
    p["style"] = a.style;
    p["style_disc"] = style_how;
    p["source"] = source.what;
    p["out"] = a.out;
    if (!q.video.empty()) p["video"] = {{"file", q.video}, {"fps", q.video_options.fps}};
    const nlohmann::json j = {{"parameters", p},
                              {"frames", frames},
                              {"timings_ms", {{"load", load_ms}, {"frames", frames_ms},
                                              {"per_frame", n ? frames_ms / static_cast<double>(n) : 0.0},
                                              {"per_frame_after_first",
                                               n > 1 ? (frames_ms - first_ms) / static_cast<double>(n - 1) : frames_ms}}}};
    ss::write_file_atomic(a.stats, j.dump(2) + "\n");
    files.push_back(a.stats);
  }
  if (!a.manifest.empty()) {
    const nlohmann::json m = {{"program", "analogy_render"}, {"style", a.style}, {"files", files}};
    ss::write_file_atomic(a.manifest, m.dump(2) + "\n");
  }
}

}  // namespace ss::apps
