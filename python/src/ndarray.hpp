// numpy <-> cv::Mat without needless copies.
//
// In: a C-contiguous array of the expected dtype is wrapped as a cv::Mat header over numpy's own
// memory (no copy); anything else (a strided slice, another dtype we accept) is converted once.
// The wrapped Mat is valid while the array object is alive, which the caller guarantees by
// holding the py::array for the duration of the call.
// Out: a cv::Mat is handed to numpy with a capsule that owns a reference to the Mat's buffer, so
// the pixels are never copied and live as long as the array does.
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace ss::py_bind {

namespace py = pybind11;

// HxWx3 uint8 (CV_8UC3) or float32 (CV_32FC3) RGB. `keep` receives the array the Mat points into.
cv::Mat rgb_in(const py::handle& obj, const char* name, py::object& keep);
// HxWx3 uint8 RGB only.
cv::Mat rgb8_in(const py::handle& obj, const char* name, py::object& keep);
// HxWx3 float32 (float64 is converted).
cv::Mat f32c3_in(const py::handle& obj, const char* name, py::object& keep);
// Whether `obj` is an array rgba_or_16bit_in takes: HxWx4 uint8, or HxWx3 / HxWx4 uint16.
bool is_rgba_or_16bit(const py::handle& obj);
// HxWx4 uint8 RGBA (CV_8UC4), HxWx3 uint16 RGB (CV_16UC3) or HxWx4 uint16 RGBA (CV_16UC4).
cv::Mat rgba_or_16bit_in(const py::handle& obj, const char* name, py::object& keep);
// HxW bool or uint8 (non-zero = inside) as CV_8UC1.
cv::Mat mask_in(const py::handle& obj, const char* name, py::object& keep);
// HxWx2 int32 (CV_32SC2), a source map.
cv::Mat source_in(const py::handle& obj, const char* name, py::object& keep);

// HxWx2 float32 (CV_32FC2), a motion field's (dx, dy) px (float64 is converted).
cv::Mat motion_in(const py::handle& obj, const char* name, py::object& keep);
// An image to warp: HxWx3 uint8 or float32 RGB, or HxW uint8 or float32 (one channel).
cv::Mat image_in(const py::handle& obj, const char* name, py::object& keep);

// Any dense cv::Mat as an array sharing its buffer: HxW for one channel, HxWxC otherwise.
py::array to_array(const cv::Mat& m);
// A CV_8UC1 0/255 mask as a bool array (a copy: numpy's bool must be 0 or 1).
py::array mask_to_bool(const cv::Mat& m);

}  // namespace ss::py_bind
