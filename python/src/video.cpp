// Bindings of ss::video: VideoWriter (an H.264 MP4 written atomically, frame by frame), and
// read_video / probe_video to look at what was written.
#include <memory>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "ss/video/video.hpp"

namespace ss::py_bind {

void bind_video(py::module_& m) {
  using ss::video::VideoWriter;
  py::class_<VideoWriter>(m, "VideoWriter",
                          "An H.264 MP4 (ss::video::VideoWriter): write(frame) each HxWx3 uint8 RGB (or HxW uint8) "
                          "frame, then finish(); nothing appears under `path` before that. As a context manager it "
                          "finishes on a normal exit and leaves no file when the block raises.")
      .def(py::init([](const std::string& path, double fps) { return VideoWriter(path, {.fps = fps}); }), py::arg("path"),
           py::arg("fps") = 24.0)
      .def(
          "write",
          [](VideoWriter& w, const py::object& frame) {
            py::object keep;
            const cv::Mat img = image_in(frame, "frame", keep);
            py::gil_scoped_release release;
            w.write(img);
          },
          py::arg("frame"))
      .def("finish", [](VideoWriter& w) {
        py::gil_scoped_release release;
        w.finish();
      })
      .def("discard", &VideoWriter::discard, "Gives the video up: no file, the temporary removed.")
      .def_property_readonly("frames", &VideoWriter::frames)
      .def_property_readonly("path", &VideoWriter::path)
      .def("__enter__", [](VideoWriter& w) -> VideoWriter& { return w; }, py::return_value_policy::reference)
      .def("__exit__", [](VideoWriter& w, const py::object& type, const py::object&, const py::object&) {
        if (type.is_none()) {
          py::gil_scoped_release release;
          w.finish();
        } else {
          w.discard();
        }
        return false;
      });

  m.def(
      "read_video",
      [](const std::string& path) {
        std::vector<cv::Mat> frames;
        {
          py::gil_scoped_release release;
          frames = ss::video::read_video(path);
        }
        py::list out;
        for (const cv::Mat& f : frames) out.append(to_array(f));
        return out;
      },
      py::arg("path"), "Every frame of a video as HxWx3 uint8 RGB.");
  m.def(
      "probe_video",
      [](const std::string& path) {
        ss::video::VideoInfo info;
        {
          py::gil_scoped_release release;
          info = ss::video::probe_video(path);
        }
        py::dict d;
        d["frames"] = info.frames;
        d["width"] = info.size.width;
        d["height"] = info.size.height;
        d["fps"] = info.fps;
        d["codec"] = info.codec;
        return d;
      },
      py::arg("path"), "{'frames', 'width', 'height', 'fps', 'codec'} of a video file ('avc1' for H.264).");
}

}  // namespace ss::py_bind
