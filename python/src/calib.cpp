// Bindings of ss::calib: CalibOptions (same fields, defaults and validation) and
// calibrate(scan_rgb, options) -> (Atlas, report), the sphere_calibrate pipeline.
#include <optional>
#include <string>
#include <tuple>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "options.hpp"
#include "ss/calib/calibrate.hpp"

namespace ss::py_bind {

namespace {

// A JSON value as the Python value json.loads would give.
py::object json_to_py(const nlohmann::json& v) {
  if (v.is_object()) {
    py::dict d;
    for (auto it = v.begin(); it != v.end(); ++it) d[py::str(it.key())] = json_to_py(it.value());
    return d;
  }
  if (v.is_array()) {
    py::list l;
    for (const auto& e : v) l.append(json_to_py(e));
    return l;
  }
  if (v.is_null()) return py::none();
  if (v.is_boolean()) return py::bool_(v.get<bool>());
  if (v.is_number_integer()) return py::int_(v.get<std::int64_t>());
  if (v.is_number()) return py::float_(v.get<double>());
  return py::str(v.get<std::string>());
}

}  // namespace

void bind_calib(py::module_& m) {
  using ss::calib::CalibOptions;
  auto opts = py::class_<CalibOptions>(m, "CalibOptions", "ss::calib::CalibOptions: see calib/README.md.");
  opts.def_readwrite("size", &CalibOptions::size)
      .def_property(
          "shape", [](const CalibOptions& o) { return std::string(ss::calib::to_string(o.shape)); },
          [](CalibOptions& o, const std::string& s) { o.shape = ss::calib::parse_shape(s); })
      .def_property(
          "hint",
          [](const CalibOptions& o) -> py::object {
            if (!o.hint) return py::none();
            return py::make_tuple(o.hint->cx, o.hint->cy, o.hint->r);
          },
          [](CalibOptions& o, const std::optional<std::tuple<double, double, double>>& h) {
            if (h) o.hint = ss::calib::Hint{std::get<0>(*h), std::get<1>(*h), std::get<2>(*h)};
            else o.hint.reset();
          })
      .def_readwrite("refine", &CalibOptions::refine)
      .def_readwrite("margin", &CalibOptions::margin)
      .def_readwrite("rays", &CalibOptions::rays)
      .def_property(
          "loss", [](const CalibOptions& o) { return std::string(ss::calib::to_string(o.loss)); },
          [](CalibOptions& o, const std::string& s) { o.loss = ss::calib::parse_loss(s); })
      .def_readwrite("loss_px", &CalibOptions::loss_px)
      .def_readwrite("final_window_frac", &CalibOptions::final_window_frac)
      .def_readwrite("inlier_px", &CalibOptions::inlier_px)
      .def_readwrite("min_support", &CalibOptions::min_support)
      .def_readwrite("closed_support", &CalibOptions::closed_support)
      .def_readwrite("min_region_contrast", &CalibOptions::min_region_contrast)
      .def_readwrite("min_axis_ratio", &CalibOptions::min_axis_ratio)
      .def_readwrite("ambiguity", &CalibOptions::ambiguity)
      .def_readwrite("min_radius_frac", &CalibOptions::min_radius_frac)
      .def_readwrite("min_rim_snr", &CalibOptions::min_rim_snr)
      .def_readwrite("min_arc_bend", &CalibOptions::min_arc_bend)
      .def_readwrite("max_spill_runs", &CalibOptions::max_spill_runs)
      .def_readwrite("max_iterations", &CalibOptions::max_iterations);
  def_options(opts, "CalibOptions",
              {"size", "shape", "hint", "refine", "margin", "rays", "loss", "loss_px", "final_window_frac",
               "inlier_px", "min_support", "closed_support", "min_region_contrast", "min_axis_ratio",
               "ambiguity", "min_radius_frac", "min_rim_snr", "min_arc_bend", "max_spill_runs",
               "max_iterations"});

  m.def(
      "calibrate",
      [](const py::object& scan, const std::optional<CalibOptions>& options) {
        const CalibOptions o = options.value_or(CalibOptions{});
        o.check();
        py::object keep;
        const cv::Mat rgb = rgb8_in(scan, "scan", keep);
        ss::calib::CalibResult r;
        nlohmann::json report;
        {
          py::gil_scoped_release release;
          r = ss::calib::calibrate(rgb, o);
          report = ss::calib::calibration_json(r, o);
        }
        return py::make_tuple(r.atlas, json_to_py(report));
      },
      py::arg("scan"), py::arg("options") = py::none(),
      "Finds the drawn sphere in an HxWx3 uint8 RGB scan, fits it (OpenCV, then Ceres) and rectifies "
      "it: returns (Atlas, report) where report holds the JSON fields sphere_calibrate writes "
      "(ellipse, initial, fit, ...). Raises ValueError when no sphere is found or it is ambiguous.");
}

}  // namespace ss::py_bind
