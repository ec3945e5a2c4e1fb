// Bindings of ss::procedural (as the submodule stylespheres.procedural): StyleOptions, TargetOptions
// (enums as their names, vectors as tuples), draw, tone, make_atlas, sphere_gbuffer,
// analytic_target and the JSON round trip of StyleOptions (the atlas JSON's "procedural" key).
#include <string>
#include <optional>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "options.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/check.hpp"
#include "ss/procedural/procedural.hpp"

namespace ss::py_bind {

namespace {
namespace sp = ss::procedural;
using Vec3 = std::tuple<double, double, double>;
using Rgb = std::tuple<int, int, int>;

cv::Vec3b rgb_value(const Rgb& t, const char* name) {
  const int v[3] = {std::get<0>(t), std::get<1>(t), std::get<2>(t)};
  for (int c : v) check_arg(c >= 0 && c <= 255, name, std::to_string(c), "three integers from 0 to 255");
  return {static_cast<uchar>(v[0]), static_cast<uchar>(v[1]), static_cast<uchar>(v[2])};
}

template <class T>
void def_vec3d(py::class_<T>& cls, const char* name, cv::Vec3d T::*field) {
  cls.def_property(
      name, [field](const T& o) { return Vec3{(o.*field)[0], (o.*field)[1], (o.*field)[2]}; },
      [field](T& o, const Vec3& v) { o.*field = {std::get<0>(v), std::get<1>(v), std::get<2>(v)}; });
}

template <class T>
void def_rgb(py::class_<T>& cls, const char* name, cv::Vec3b T::*field) {
  cls.def_property(
      name, [field](const T& o) { return Rgb{(o.*field)[0], (o.*field)[1], (o.*field)[2]}; },
      [field, name](T& o, const Rgb& v) { o.*field = rgb_value(v, name); });
}

nlohmann::json json_from_py(const py::object& obj, const char* name) {
  const std::string text = py::isinstance<py::str>(obj) ? py::cast<std::string>(obj)
                                                        : py::cast<std::string>(py::module_::import("json").attr("dumps")(obj));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    check_arg(false, name, text.substr(0, 40), "a JSON object (a dict or its text)");
  }
  return j;
}

py::object json_to_py(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
}  // namespace

void bind_procedural(py::module_& m) {
  auto style = py::class_<sp::StyleOptions>(
      m, "StyleOptions",
      "ss::procedural::StyleOptions: the same field names, defaults and validation; kind and shading as "
      "their names ('grain', 'hatching', 'stipple', 'watercolor', 'outlined'; 'smooth', 'toon'); light as "
      "an (x, y, z) tuple, paper and ink as (r, g, b). StyleOptions.defaults(kind) gives a kind's colours.");
  style.def_property(
      "kind", [](const sp::StyleOptions& o) { return std::string(sp::to_string(o.kind)); },
      [](sp::StyleOptions& o, const std::string& v) { o.kind = sp::parse_style_kind(v); });
  style.def_readwrite("seed", &sp::StyleOptions::seed);
  def_vec3d(style, "light", &sp::StyleOptions::light);
  style.def_property(
      "shading", [](const sp::StyleOptions& o) { return std::string(sp::to_string(o.shading)); },
      [](sp::StyleOptions& o, const std::string& v) { o.shading = sp::parse_shading(v); });
  style.def_readwrite("toon_levels", &sp::StyleOptions::toon_levels).def_readwrite("ambient", &sp::StyleOptions::ambient);
  def_rgb(style, "paper", &sp::StyleOptions::paper);
  def_rgb(style, "ink", &sp::StyleOptions::ink);
  style.def_readwrite("scale", &sp::StyleOptions::scale)
      .def_readwrite("grain_strength", &sp::StyleOptions::grain_strength)
      .def_readwrite("hatch_spacing", &sp::StyleOptions::hatch_spacing)
      .def_readwrite("hatch_angle", &sp::StyleOptions::hatch_angle)
      .def_readwrite("hatch_width", &sp::StyleOptions::hatch_width)
      .def_readwrite("hatch_length", &sp::StyleOptions::hatch_length)
      .def_readwrite("hatch_jitter", &sp::StyleOptions::hatch_jitter)
      .def_readwrite("cross_hatch", &sp::StyleOptions::cross_hatch)
      .def_readwrite("cross_threshold", &sp::StyleOptions::cross_threshold)
      .def_readwrite("stipple_cell", &sp::StyleOptions::stipple_cell)
      .def_readwrite("dot_radius", &sp::StyleOptions::dot_radius)
      .def_readwrite("wash_edge_px", &sp::StyleOptions::wash_edge_px)
      .def_readwrite("granulation", &sp::StyleOptions::granulation)
      .def_readwrite("outline", &sp::StyleOptions::outline)
      .def_readwrite("outline_px", &sp::StyleOptions::outline_px)
      .def_property_readonly("has_outline", &sp::StyleOptions::has_outline);
  static const std::vector<std::string> style_fields = {"kind", "seed", "light", "shading", "toon_levels", "ambient", "paper", "ink", "scale", "grain_strength",
               "hatch_spacing", "hatch_angle", "hatch_width", "hatch_length", "hatch_jitter", "cross_hatch",
               "cross_threshold", "stipple_cell", "dot_radius", "wash_edge_px", "granulation", "outline", "outline_px"};
  def_options(style, "StyleOptions", style_fields);
  style.def_static(
           "defaults",
           [](const std::string& kind, const py::kwargs& kw) {
             sp::StyleOptions o = sp::default_options(sp::parse_style_kind(kind));
             set_fields(py::cast(&o, py::return_value_policy::reference), kw, style_fields, "StyleOptions");
             o.check();
             return o;
           },
           py::arg("kind"), "ss::procedural::default_options(kind), then the keywords set as fields.")
      .def_static(
          "from_json",
          [](const py::object& j) { return sp::style_options_from_json(json_from_py(j, "json")); }, py::arg("json"),
          "StyleOptions from the JSON written by to_json (a dict or its text), as the atlas JSON's \"procedural\" key.")
      .def_static(
          "from_atlas",
          [](const std::string& json_path) {
            const nlohmann::json j = load_atlas_json(json_path);
            check_arg(j.contains("procedural"), "json_path", json_path, "an atlas JSON with a \"procedural\" key");
            return sp::style_options_from_json(j["procedural"]);
          },
          py::arg("json_path"), "The StyleOptions a bundled procedural atlas (data/styles/*.json) was drawn with.")
      .def("to_json", [](const sp::StyleOptions& o) { return json_to_py(sp::to_json(o)); });

  auto target = py::class_<sp::TargetOptions>(
      m, "TargetOptions",
      "ss::procedural::TargetOptions: shape as its name ('sphere', 'ellipsoid', 'torus', 'capsule', 'blob'), axes "
      "and rotation as (x, y, z) tuples, spheres as a list of (x, y, z, r).");
  target.def_property(
      "shape", [](const sp::TargetOptions& o) { return std::string(sp::to_string(o.shape)); },
      [](sp::TargetOptions& o, const std::string& v) { o.shape = sp::parse_shape(v); });
  target.def_readwrite("width", &sp::TargetOptions::width)
      .def_readwrite("height", &sp::TargetOptions::height)
      .def_readwrite("cx", &sp::TargetOptions::cx)
      .def_readwrite("cy", &sp::TargetOptions::cy)
      .def_readwrite("radius", &sp::TargetOptions::radius)
      .def_readwrite("minor_radius", &sp::TargetOptions::minor_radius);
  def_vec3d(target, "axes", &sp::TargetOptions::axes);
  target.def_readwrite("half_length", &sp::TargetOptions::half_length);
  target.def_property(
      "spheres",
      [](const sp::TargetOptions& o) {
        std::vector<std::tuple<double, double, double, double>> v;
        for (const cv::Vec4d& s : o.spheres) v.emplace_back(s[0], s[1], s[2], s[3]);
        return v;
      },
      [](sp::TargetOptions& o, const std::vector<std::tuple<double, double, double, double>>& v) {
        o.spheres.clear();
        for (const auto& s : v) o.spheres.emplace_back(std::get<0>(s), std::get<1>(s), std::get<2>(s), std::get<3>(s));
      });
  target.def_readwrite("smoothness", &sp::TargetOptions::smoothness);
  def_vec3d(target, "rotation", &sp::TargetOptions::rotation);
  target.def_readwrite("band", &sp::TargetOptions::band);
  def_options(target, "TargetOptions",
              {"shape", "width", "height", "cx", "cy", "radius", "minor_radius", "axes", "half_length", "spheres",
               "smoothness", "rotation", "band"});

  m.def(
      "draw",
      [](const GBuffer& gb, const sp::StyleOptions& o) {
        o.check();
        cv::Mat out;
        {
          py::gil_scoped_release release;
          out = sp::draw(gb, o);
        }
        return to_array(out);
      },
      py::arg("gbuffer"), py::arg("style"),
      "The style drawn on the target: HxWx3 uint8 RGB, the whole image (paper outside, outline in the band).");
  m.def(
      "tone",
      [](const GBuffer& gb, const sp::StyleOptions& o) {
        o.check();
        cv::Mat out;
        {
          py::gil_scoped_release release;
          out = sp::tone(gb, o);
        }
        return to_array(out);
      },
      py::arg("gbuffer"), py::arg("style"), "HxW float32 tone in [0, 1], 1 outside the object.");
  auto around = py::class_<sp::SurroundOptions>(
      m, "SurroundOptions",
      "ss::procedural::SurroundOptions: a cast shadow, the table's edge and a backdrop drawn around an atlas's "
      "sphere (the truth has none); backdrop_colour as (r, g, b).");
  around.def_readwrite("shadow", &sp::SurroundOptions::shadow)
      .def_readwrite("shadow_angle", &sp::SurroundOptions::shadow_angle)
      .def_readwrite("shadow_length", &sp::SurroundOptions::shadow_length)
      .def_readwrite("shadow_width", &sp::SurroundOptions::shadow_width)
      .def_readwrite("table_edge", &sp::SurroundOptions::table_edge)
      .def_readwrite("table_height", &sp::SurroundOptions::table_height)
      .def_readwrite("table_edge_px", &sp::SurroundOptions::table_edge_px)
      .def_readwrite("backdrop", &sp::SurroundOptions::backdrop);
  def_rgb(around, "backdrop_colour", &sp::SurroundOptions::backdrop_colour);
  def_options(around, "SurroundOptions",
              {"shadow", "shadow_angle", "shadow_length", "shadow_width", "table_edge", "table_height", "table_edge_px",
               "backdrop", "backdrop_colour"});
  m.def(
      "make_atlas",
      [](const sp::StyleOptions& o, int size, int margin, const std::optional<sp::SurroundOptions>& surroundings,
         int paper_px) {
        o.check();
        py::gil_scoped_release release;
        if (surroundings) return sp::make_atlas(o, *surroundings, size, margin, paper_px);
        return sp::make_atlas(o, size, margin);
      },
      py::arg("style"), py::arg("size") = 256, py::arg("margin") = 16, py::arg("surroundings") = py::none(),
      py::arg("paper_px") = 96,
      "The style drawn on a sphere, as an Atlas (size px, centre (size-1)/2, radius size/2 - margin); with "
      "`surroundings` (SurroundOptions) they are drawn around it, the atlas carries their exact classification and "
      "a paper_px square sample of the paper.");
  m.def(
      "sphere_gbuffer",
      [](int size, double radius, int band) {
        py::gil_scoped_release release;
        return sp::sphere_gbuffer(size, radius, band);
      },
      py::arg("size"), py::arg("radius"), py::arg("band") = kDefaultBand, "An orthographic sphere centred in size x size.");
  m.def(
      "analytic_target",
      [](const sp::TargetOptions& o) {
        o.check();
        py::gil_scoped_release release;
        return sp::analytic_target(o);
      },
      py::arg("options") = sp::TargetOptions{}, "The G-buffer of an analytic shape (one orthographic ray per pixel).");
}

}  // namespace ss::py_bind
