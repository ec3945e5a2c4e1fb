// Bindings of what a sequence of frames is made from: CameraPath (ss/render/camera_path.hpp), its
// cameras per frame, and MeshSequence (ss/mesh/sequence.hpp), a deforming mesh's frames as Mesh.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "options.hpp"
#include "ss/mesh/sequence.hpp"
#include "ss/render/camera_path.hpp"

namespace ss::py_bind {

namespace {

using ss::render::CameraKeyframe;
using ss::render::CameraOptions;
using ss::render::CameraPath;

// {"frame" or "time": at, and each field the keyframe sets}.
py::dict keyframe_to_python(const CameraPath& path, const CameraKeyframe& key) {
  py::dict d;
  if (path.timing == ss::render::PathTiming::Frames) d["frame"] = static_cast<long long>(key.at);
  else d["time"] = key.at;
  for (const auto& f : ss::render::camera_fields()) {
    if (key.sets(f.name)) d[py::str(std::string(f.name))] = to_python(f.get(key.values));
  }
  return d;
}

}  // namespace

void bind_sequence(py::module_& m) {
  py::class_<CameraPath>(m, "CameraPath",
                         "ss::render::CameraPath: keyframes of camera fields, interpolated per frame "
                         "(modules/render/README.md, 'Camera paths', has the JSON format).")
      .def_static("load", &ss::render::load_camera_path, py::arg("path"),
                  "Reads a camera path file; a malformed one raises ValueError naming the keyframe and field.")
      .def_static("parse", &ss::render::parse_camera_path, py::arg("json"), py::arg("source") = "(text)",
                  "The same from JSON text (json.dumps of a dict).")
      .def_property_readonly("interpolation",
                             [](const CameraPath& p) { return std::string(ss::render::kPathInterpolationNames[std::size_t(p.interpolation)]); })
      .def_property_readonly("timing",
                             [](const CameraPath& p) { return p.timing == ss::render::PathTiming::Frames ? "frames" : "seconds"; })
      .def_property_readonly("keyframes",
                             [](const CameraPath& p) {
                               py::list out;
                               for (const auto& k : p.keyframes) out.append(keyframe_to_python(p, k));
                               return out;
                             })
      .def(
          "frame_count", [](const CameraPath& p, double fps) { return ss::render::frame_count(p, fps); },
          py::arg("fps") = 24.0, "The frames the path spans: its last keyframe's frame + 1.")
      .def(
          "frames",
          [](const CameraPath& p, std::optional<int> count, const std::optional<CameraOptions>& base, double fps) {
            return ss::render::frames(p, count.value_or(ss::render::frame_count(p, fps)), base.value_or(CameraOptions{}), fps);
          },
          py::arg("count") = py::none(), py::arg("base") = py::none(), py::arg("fps") = 24.0,
          "A Camera per frame 0 .. count - 1 (by default frame_count(fps)): `base` (the size, and the fields no keyframe "
          "sets) with the path's channels interpolated.");

  using ss::mesh::MeshSequence;
  py::class_<MeshSequence>(m, "MeshSequence",
                           "ss::mesh::MeshSequence: one mesh file per frame of a deforming animation, named by a "
                           "printf pattern ('walk_%04d.obj'), every frame with the first one's vertices and faces.")
      .def(py::init([](const std::string& pattern, int start, int frames, const std::optional<ss::mesh::LoadOptions>& load) {
             const ss::mesh::SequenceOptions so{.start = start, .frames = frames};
             const ss::mesh::LoadOptions lo = load.value_or(ss::mesh::LoadOptions{});
             py::gil_scoped_release release;
             return MeshSequence::load(pattern, so, lo);
           }),
           py::arg("pattern"), py::arg("start") = -1, py::arg("frames") = 0, py::arg("load") = py::none(),
           "Reads every frame (start -1: from 0 if that file exists, else 1; frames 0: up to the first missing "
           "number) and refuses, with ValueError naming the file, a missing file or a frame whose vertices or faces "
           "differ from the first's.")
      .def("__len__", &MeshSequence::size)
      .def_property_readonly("sources", &MeshSequence::sources)
      .def("frame", &MeshSequence::frame, py::arg("i"), "Frame i as a Mesh (the first frame's triangles).")
      .def(
          "bounding_sphere",
          [](const MeshSequence& s) {
            const auto b = s.bounding_sphere();
            return py::make_tuple(py::make_tuple(b.center.x(), b.center.y(), b.center.z()), b.radius);
          },
          "((x, y, z), radius) around every frame: pass it as render(..., bounds=) to frame them all alike.");
}

}  // namespace ss::py_bind
