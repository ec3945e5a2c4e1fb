#include "ndarray.hpp"

#include <cstdint>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"

namespace ss::py_bind {

namespace {

std::string dtype_name(const py::dtype& dt) { return std::string(py::str(static_cast<py::handle>(dt))); }

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// A C-contiguous array of dtype T and the given channel count (0 = 2-D), converting only when
// the input is not already one.
template <class T>
py::array_t<T> contiguous(const py::handle& obj, const char* name, int channels, const char* expected) {
  if (!py::isinstance<py::array>(obj)) {
    fail_arg(name, std::string(py::str(py::type::of(obj).attr("__name__"))), expected);
  }
  auto a = py::reinterpret_borrow<py::array>(obj);
  const bool shape_ok = channels == 0 ? a.ndim() == 2 : (a.ndim() == 3 && a.shape(2) == channels);
  if (!shape_ok || a.shape(0) < 1 || a.shape(1) < 1) fail_arg(std::string(name) + " shape", shape_of(a), expected);
  // forcecast converts only what it must; c_style copies only a non-contiguous input.
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

template <class T>
cv::Mat wrap(const py::array_t<T>& a, int type) {
  return cv::Mat(int(a.shape(0)), int(a.shape(1)), type, const_cast<T*>(a.data()));
}

}  // namespace

cv::Mat rgb_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxWx3 uint8 or float32 RGB array";
  if (py::isinstance<py::array>(obj)) {
    const auto dt = py::reinterpret_borrow<py::array>(obj).dtype();
    if (dt.is(py::dtype::of<float>()) || dt.is(py::dtype::of<double>())) {
      auto a = contiguous<float>(obj, name, 3, expected);
      keep = a;
      return wrap(a, CV_32FC3);
    }
    if (!dt.is(py::dtype::of<std::uint8_t>())) fail_arg(std::string(name) + " dtype", dtype_name(dt), expected);
  }
  auto a = contiguous<std::uint8_t>(obj, name, 3, expected);
  keep = a;
  return wrap(a, CV_8UC3);
}

cv::Mat rgb8_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxWx3 uint8 RGB array";
  if (py::isinstance<py::array>(obj)) {
    const auto dt = py::reinterpret_borrow<py::array>(obj).dtype();
    if (!dt.is(py::dtype::of<std::uint8_t>())) fail_arg(std::string(name) + " dtype", dtype_name(dt), expected);
  }
  auto a = contiguous<std::uint8_t>(obj, name, 3, expected);
  keep = a;
  return wrap(a, CV_8UC3);
}

bool is_rgba_or_16bit(const py::handle& obj) {
  if (!py::isinstance<py::array>(obj)) return false;
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.ndim() != 3) return false;
  if (a.dtype().is(py::dtype::of<std::uint8_t>())) return a.shape(2) == 4;
  return a.dtype().is(py::dtype::of<std::uint16_t>()) && (a.shape(2) == 3 || a.shape(2) == 4);
}

cv::Mat rgba_or_16bit_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxWx4 uint8 RGBA, or HxWx3 / HxWx4 uint16 array";
  if (!is_rgba_or_16bit(obj)) fail_arg(name, "another array", expected);
  const auto a = py::reinterpret_borrow<py::array>(obj);
  const int channels = int(a.shape(2));
  if (a.dtype().is(py::dtype::of<std::uint8_t>())) {
    auto c = contiguous<std::uint8_t>(obj, name, channels, expected);
    keep = c;
    return wrap(c, CV_8UC(channels));
  }
  auto c = contiguous<std::uint16_t>(obj, name, channels, expected);
  keep = c;
  return wrap(c, CV_16UC(channels));
}

cv::Mat f32c3_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxWx3 float32 array";
  if (py::isinstance<py::array>(obj)) {
    const auto dt = py::reinterpret_borrow<py::array>(obj).dtype();
    if (dt.kind() != 'f') fail_arg(std::string(name) + " dtype", dtype_name(dt), expected);
  }
  auto a = contiguous<float>(obj, name, 3, expected);
  keep = a;
  return wrap(a, CV_32FC3);
}

cv::Mat mask_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxW bool or uint8 mask";
  if (!py::isinstance<py::array>(obj)) fail_arg(name, std::string(py::str(py::type::of(obj).attr("__name__"))), expected);
  auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.dtype().is(py::dtype::of<bool>())) {
    // numpy bools are single bytes 0/1: the same memory read as uint8, non-zero = inside.
    if (a.ndim() != 2) fail_arg(std::string(name) + " shape", shape_of(a), expected);
    auto c = py::array::ensure(a, py::array::c_style);
    keep = c;
    return cv::Mat(int(c.shape(0)), int(c.shape(1)), CV_8UC1, const_cast<void*>(c.data()));
  }
  if (!a.dtype().is(py::dtype::of<std::uint8_t>())) fail_arg(std::string(name) + " dtype", dtype_name(a.dtype()), expected);
  auto c = contiguous<std::uint8_t>(obj, name, 0, expected);
  keep = c;
  return wrap(c, CV_8UC1);
}

cv::Mat source_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxWx2 int32 source map";
  if (py::isinstance<py::array>(obj)) {
    const auto dt = py::reinterpret_borrow<py::array>(obj).dtype();
    if (dt.kind() != 'i') fail_arg(std::string(name) + " dtype", dtype_name(dt), expected);
  }
  auto a = contiguous<std::int32_t>(obj, name, 2, expected);
  keep = a;
  return wrap(a, CV_32SC2);
}

cv::Mat motion_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxWx2 float32 motion field (dx, dy) px";
  if (py::isinstance<py::array>(obj)) {
    const auto dt = py::reinterpret_borrow<py::array>(obj).dtype();
    if (dt.kind() != 'f') fail_arg(std::string(name) + " dtype", dtype_name(dt), expected);
  }
  auto a = contiguous<float>(obj, name, 2, expected);
  keep = a;
  return wrap(a, CV_32FC2);
}

cv::Mat image_in(const py::handle& obj, const char* name, py::object& keep) {
  const char* expected = "an HxWx3 or HxW uint8 or float32 image";
  if (!py::isinstance<py::array>(obj)) fail_arg(name, std::string(py::str(py::type::of(obj).attr("__name__"))), expected);
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.ndim() != 2) return rgb_in(obj, name, keep);
  if (a.dtype().is(py::dtype::of<std::uint8_t>())) {
    auto c = contiguous<std::uint8_t>(obj, name, 0, expected);
    keep = c;
    return wrap(c, CV_8UC1);
  }
  if (a.dtype().kind() != 'f') fail_arg(std::string(name) + " dtype", dtype_name(a.dtype()), expected);
  auto c = contiguous<float>(obj, name, 0, expected);
  keep = c;
  return wrap(c, CV_32FC1);
}

py::array to_array(const cv::Mat& m) {
  if (m.empty()) return py::array();
  py::dtype dt;
  switch (m.depth()) {
    case CV_8U: dt = py::dtype::of<std::uint8_t>(); break;
    case CV_16U: dt = py::dtype::of<std::uint16_t>(); break;
    case CV_32S: dt = py::dtype::of<std::int32_t>(); break;
    case CV_32F: dt = py::dtype::of<float>(); break;
    case CV_64F: dt = py::dtype::of<double>(); break;
    default: throw std::invalid_argument("to_array: unsupported cv::Mat depth");
  }
  auto* owner = new cv::Mat(m);  // shares the buffer, holds a reference to it
  py::capsule base(owner, [](void* p) { delete static_cast<cv::Mat*>(p); });
  const auto es = static_cast<py::ssize_t>(m.elemSize1());
  if (m.channels() == 1) {
    return py::array(dt, {py::ssize_t(m.rows), py::ssize_t(m.cols)},
                     {py::ssize_t(m.step[0]), py::ssize_t(m.step[1])}, owner->data, base);
  }
  return py::array(dt, {py::ssize_t(m.rows), py::ssize_t(m.cols), py::ssize_t(m.channels())},
                   {py::ssize_t(m.step[0]), py::ssize_t(m.step[1]), es}, owner->data, base);
}

py::array mask_to_bool(const cv::Mat& m) {
  check_image(m, "mask", CV_8UC1);
  py::array_t<bool> out({py::ssize_t(m.rows), py::ssize_t(m.cols)});
  auto v = out.mutable_unchecked<2>();
  for (int y = 0; y < m.rows; ++y) {
    const auto* p = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < m.cols; ++x) v(y, x) = p[x] != 0;
  }
  return out;
}

}  // namespace ss::py_bind
