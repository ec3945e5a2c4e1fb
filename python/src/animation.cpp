// Bindings of ss::sequence: render_sequence, a turntable, a camera path or a mesh sequence rendered
// through one renderer and drawn by the temporal synthesis, as analogy_render --frames (the same
// call, the same bytes); SequenceRenderer, the same step one frame at a time for a host program
// that makes each frame's mesh and camera itself (the Blender add-on); warping_error, Lai et al.'s
// measure along an exact motion.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "ss/core/check.hpp"
#include "ss/core/frame_pattern.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/row_bands.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/mesh/sequence.hpp"
#include "ss/render/camera_path.hpp"
#include "ss/sequence/frame_sources.hpp"
#include "ss/sequence/sequence.hpp"
#include "ss/sequence/warping_error.hpp"
#include "ss/synth/compose.hpp"
#include "ss/video/video.hpp"

namespace ss::py_bind {

namespace {

// One frame as Python keeps it (Frame's views, owned).
struct SequenceFrame {
  std::size_t index = 0;
  ss::render::CameraOptions camera;
  GBuffer gb;
  ss::synth::Result result;
  std::optional<ss::motion::MotionField> to_previous, from_previous;
  ss::sequence::FrameTimings timings;
  bool with_history = false;
  std::string path;  // the file written, "" when none
};

// A sequence::Frame as Python keeps it: the images shared, not copied (the renderer and the motion
// write into buffers no one else holds), or only the counts.
SequenceFrame kept_frame(const ss::sequence::Frame& f, bool keep) {
  SequenceFrame s;
  s.index = f.index;
  s.camera = f.camera;
  s.timings = f.timings;
  s.with_history = f.with_history;
  if (keep) {
    s.gb = f.gb;
    s.result = f.result;
    if (f.motion_to_previous) s.to_previous = *f.motion_to_previous;
    if (f.motion_from_previous) s.from_previous = *f.motion_from_previous;
  } else {
    s.result.kept_pixels = f.result.kept_pixels;
  }
  return s;
}

// ss.SequenceRenderer: a Sequencer with its own renderer, and the meshes it reads kept (the Python
// objects may go away between draws).
class SequenceRenderer {
 public:
  SequenceRenderer(const StyleAtlas& atlas, const ss::synth::Options& synthesis, const ss::sequence::Options& options)
      : atlas_(atlas), sequencer_(renderer_, atlas_, synthesis, options) {}

  SequenceFrame draw(const ss::mesh::Mesh& mesh, const ss::render::Camera& camera, bool keep) {
    mesh.check();
    ss::mesh::Mesh& slot = meshes_[sequencer_.frames_drawn() % 2];  // the other holds the previous frame's
    slot = mesh;
    return kept_frame(sequencer_.draw(slot, camera), keep);
  }
  const ss::sequence::Sequencer& sequencer() const { return sequencer_; }

 private:
  StyleAtlas atlas_;
  ss::render::Renderer renderer_;
  ss::sequence::Sequencer sequencer_;
  ss::mesh::Mesh meshes_[2];
};

py::object field_dict(const std::optional<ss::motion::MotionField>& f) {
  if (!f) return py::none();
  py::dict d;
  d["motion"] = to_array(f->motion);
  d["disocclusion"] = mask_to_bool(f->disocclusion);
  return d;
}

}  // namespace

void bind_animation(py::module_& m) {
  py::class_<SequenceFrame>(m, "SequenceFrame", "One frame of render_sequence.")
      .def_readonly("index", &SequenceFrame::index)
      .def_readonly("camera", &SequenceFrame::camera, "the frame's camera options")
      .def_readonly("gbuffer", &SequenceFrame::gb, "the frame's GBuffer (keep=True)")
      .def_readonly("result", &SequenceFrame::result, "the frame's SynthResult (keep=True)")
      .def_readonly("path", &SequenceFrame::path, "the file written, '' when none")
      .def_readonly("with_history", &SequenceFrame::with_history,
                    "drawn with the previous frame's history (not the first frame, the temporal mode on, the "
                    "same triangles as the previous frame)")
      .def_property_readonly("kept_pixels", [](const SequenceFrame& f) { return f.result.kept_pixels; })
      .def_property_readonly("motion_to_previous", [](const SequenceFrame& f) { return field_dict(f.to_previous); },
                             "{'motion': HxWx2 float32, 'disocclusion': HxW bool} of this frame's pixels to the "
                             "previous frame, or None")
      .def_property_readonly("motion_from_previous", [](const SequenceFrame& f) { return field_dict(f.from_previous); },
                             "the same of the previous frame's pixels to this frame (motion=True), or None")
      .def_property_readonly("timings_ms", [](const SequenceFrame& f) {
        py::dict d;
        d["render"] = f.timings.render;
        d["motion"] = f.timings.motion;
        d["synthesis"] = f.timings.synthesis;
        d["total"] = f.timings.total;
        return d;
      });

  m.def(
      "render_sequence",
      [](const StyleAtlas& atlas, const std::optional<std::string>& mesh_path, long long frames, double orbit,
         const std::optional<ss::render::CameraPath>& camera_path, const std::optional<std::string>& mesh_sequence,
         const std::optional<ss::render::CameraOptions>& camera, const std::optional<ss::synth::Options>& options,
         const std::optional<ss::mesh::LoadOptions>& load, const std::optional<std::string>& out,
         const std::optional<std::string>& video, double fps, bool motion, const std::optional<bool>& keep,
         const std::string& background) {
        const ss::render::CameraOptions c = camera.value_or(ss::render::CameraOptions{});
        const ss::synth::Options o = options.value_or(ss::synth::Options{});
        const ss::mesh::LoadOptions lo = load.value_or(ss::mesh::LoadOptions{});
        c.check();
        o.check();
        lo.check();
        check_arg(mesh_path.has_value() != mesh_sequence.has_value(), "mesh", mesh_path.value_or("None"),
                  "a mesh file, or mesh_sequence instead (one of them)");
        check_arg(frames >= 0, "frames", frames, "1 or more (0: a camera path's or mesh sequence's own count)");
        check_arg(frames > 0 || camera_path || mesh_sequence, "frames", frames, "1 or more for an orbit");
        check_arg(!(camera_path && mesh_sequence), "camera_path", "a path", "None with mesh_sequence");
        std::optional<ss::FramePattern> pattern;
        if (out) pattern.emplace(*out, "out");
        ss::video::VideoOptions vo;
        vo.fps = fps;
        vo.check();
        // The frames' background, as analogy_render --background (the paper seeded as the synthesis).
        ss::synth::Background bg = ss::synth::parse_background(background);
        bg.seed = o.seed;
        check_arg(!(video && bg.kind == ss::synth::Background::Kind::Transparent), "background", background,
                  "paper, paper-flat or a colour with a video (an MP4 has no alpha)");
        const bool kept = keep.value_or(!out.has_value());
        std::vector<SequenceFrame> result;
        {
          py::gil_scoped_release release;
          std::optional<ss::mesh::Mesh> mesh;
          std::optional<ss::mesh::MeshSequence> meshes;
          std::unique_ptr<ss::sequence::FrameSource> source;
          if (mesh_sequence) {
            ss::mesh::SequenceOptions so;
            so.frames = static_cast<int>(frames);
            meshes = ss::mesh::MeshSequence::load(*mesh_sequence, so, lo);
            source = std::make_unique<ss::sequence::MeshFrames>(*meshes, c);
          } else {
            mesh = ss::mesh::load(*mesh_path, lo);
            if (camera_path) {
              const int count = frames ? static_cast<int>(frames) : ss::render::frame_count(*camera_path, fps);
              source = std::make_unique<ss::sequence::PathFrames>(*mesh, *camera_path, c, static_cast<std::size_t>(count), fps);
            } else {
              source = std::make_unique<ss::sequence::Orbit>(*mesh, c, orbit, static_cast<std::size_t>(frames));
            }
          }
          std::optional<ss::video::VideoWriter> writer;
          if (video) writer.emplace(*video, vo);
          ss::render::Renderer renderer;
          ss::sequence::Options so;
          so.motion_from_previous = motion;
          so.motion_to_previous = motion;
          so.images.initial = kept;  // a frame not kept is only composed: no lit sphere for it
          cv::Mat sheet;  // the background's sheet, made at the first frame
          ss::sequence::render_sequence(renderer, *source, atlas, o, so, [&](const ss::sequence::Frame& f) {
            SequenceFrame s = kept_frame(f, kept);
            if (pattern || writer) {
              if (sheet.empty() && bg.kind != ss::synth::Background::Kind::Transparent) {
                sheet = ss::synth::background_sheet(atlas, bg, f.result.rgb.size());  // made once
              }
              // Beside the next frame's render (one thread, when pipelined): the rest of the count.
              const int compose_threads = std::max(1, ss::thread_count(o.threads) - 1);
              const cv::Mat image = ss::synth::compose(f.result, f.gb.mask, atlas, bg, sheet, compose_threads);
              if (pattern) {
                s.path = pattern->path(static_cast<long long>(f.index));
                write_image(s.path, image);
              }
              if (writer) writer->write(image);
            }
            result.push_back(std::move(s));
          });
          if (writer) writer->finish();
        }
        return result;
      },
      py::arg("atlas"), py::arg("mesh") = py::none(), py::arg("frames") = 0, py::arg("orbit") = 0.0,
      py::arg("camera_path") = py::none(), py::arg("mesh_sequence") = py::none(), py::arg("camera") = py::none(),
      py::arg("options") = py::none(), py::arg("load") = py::none(), py::arg("out") = py::none(),
      py::arg("video") = py::none(), py::arg("fps") = 24.0, py::arg("motion") = false, py::arg("keep") = py::none(),
      py::arg("background") = "paper",
      "A sequence rendered through one renderer and drawn by the temporal synthesis (SynthOptions.temporal; off = "
      "independent frames), as analogy_render --frames: the same bytes. `mesh` (a file) with `frames` and `orbit` "
      "(frame i at camera.azimuth + i * orbit / frames) or `camera_path` (a CameraPath; frames 0 = its own count "
      "at `fps`), or `mesh_sequence` (a printf pattern of mesh files; frames 0 = every file). `out`: a printf "
      "pattern (turn_%04d.png) each frame's image is written to, atomically, as it is drawn, on `background` "
      "(as ss.compose and analogy_render --background take it); `video`: an H.264 MP4 at `fps`. Returns a list of SequenceFrame; with keep (the default without `out`) each holds its "
      "GBuffer, SynthResult and, with motion=True, the exact motion between it and the previous frame both ways.");

  py::class_<SequenceRenderer>(
      m, "SequenceRenderer",
      "render_sequence one frame at a time, for a host program that makes each frame's mesh and camera itself "
      "(the Blender add-on): draw(mesh, camera) renders the frame with its own renderer and draws it by the "
      "temporal synthesis with the previous frame's history along the exact motion. The same frames give "
      "render_sequence's bytes. A frame whose mesh has other triangles than the previous frame's (no exact "
      "motion) is drawn without history (SequenceFrame.with_history False) and counted in triangle_changes.")
      .def(py::init([](const StyleAtlas& atlas, const std::optional<ss::synth::Options>& options, bool motion) {
             ss::sequence::Options so;
             so.motion_from_previous = motion;
             so.motion_to_previous = motion;
             return std::make_unique<SequenceRenderer>(atlas, options.value_or(ss::synth::Options{}), so);
           }),
           py::arg("atlas"), py::arg("options") = py::none(), py::arg("motion") = false,
           "`options` SynthOptions (a full-* search is refused); motion=True also gives each frame the exact "
           "motion between it and the previous frame both ways.")
      .def(
          "draw",
          [](SequenceRenderer& r, const ss::mesh::Mesh& mesh, const ss::render::Camera& camera, bool keep) {
            py::gil_scoped_release release;
            return r.draw(mesh, camera, keep);
          },
          py::arg("mesh"), py::arg("camera"), py::arg("keep") = true,
          "Draws the next frame of `mesh` (a Mesh) seen by `camera` (a PlacedCamera): a SequenceFrame (its "
          "camera field is the default Camera; keep=False keeps only the counts).")
      .def_property_readonly("frames_drawn", [](const SequenceRenderer& r) { return r.sequencer().frames_drawn(); })
      .def_property_readonly("triangle_changes", [](const SequenceRenderer& r) { return r.sequencer().triangle_changes(); },
                             "frames whose triangles differed from the previous frame's (drawn without history)");

  m.def(
      "frame_path",
      [](const std::string& pattern, long long number, const std::string& what) {
        check_arg(number >= 0, "number", number, "0 or more");
        return ss::FramePattern(pattern, what).path(number);
      },
      py::arg("pattern"), py::arg("number"), py::arg("what") = "pattern",
      "The name of frame `number` in a printf pattern with one %d conversion (turn_%04d.png, 7 -> "
      "turn_0007.png), as render_sequence's `out` and analogy_render --out name frames; ValueError naming "
      "`what` for a pattern without exactly one conversion or with another % sequence.");
  m.def("is_frame_pattern", [](const std::string& text) { return ss::FramePattern::is_pattern(text); },
        py::arg("text"), "Whether `text` holds a % conversion at all (a plain file name does not).");

  m.def(
      "warping_error",
      [](const py::handle& frame, const py::handle& next, const py::handle& motion, const py::handle& disocclusion) {
        py::object k0, k1, k2;
        const cv::Mat a = rgb8_in(frame, "frame", k0), b = rgb8_in(next, "next", k1);
        const py::array_t<float, py::array::c_style | py::array::forcecast> mo(py::reinterpret_borrow<py::object>(motion));
        check_arg(mo.ndim() == 3 && mo.shape(2) == 2, "motion", std::to_string(mo.ndim()) + " dimensions",
                  "an HxWx2 float32 array");
        ss::motion::MotionField f;
        f.motion = cv::Mat(static_cast<int>(mo.shape(0)), static_cast<int>(mo.shape(1)), CV_32FC2,
                           const_cast<float*>(mo.data())).clone();
        f.disocclusion = mask_in(disocclusion, "disocclusion", k2).clone();
        f.disocclusion.setTo(255, f.disocclusion);
        const ss::sequence::WarpingError e = ss::sequence::warping_error(a, b, f);
        py::dict d;
        d["mean_squared"] = e.mean_squared;
        d["pixels"] = e.pixels;
        return d;
      },
      py::arg("frame"), py::arg("next"), py::arg("motion"), py::arg("disocclusion"),
      "The warping error of Lai et al. 2018: the mean squared luminance difference (0..255 levels) between "
      "`frame` and `next` warped back along `motion` (HxWx2 float32, frame's pixels to next, as "
      "SequenceFrame.motion_from_previous of the next frame gives it) bilinearly, over the pixels neither "
      "disoccluded nor landing off the image: {'mean_squared', 'pixels'}.");
}

}  // namespace ss::py_bind
