// Bindings of ss::core: Atlas (StyleAtlas), GBuffer, lit_sphere, image files.
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <tuple>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "ss/core/core.hpp"

namespace ss::py_bind {

namespace {

std::tuple<int, int, int> rgb_tuple(const cv::Vec3b& c) { return {c[0], c[1], c[2]}; }
cv::Vec3b to_vec3b(const std::tuple<int, int, int>& t, const char* name) {
  for (int v : {std::get<0>(t), std::get<1>(t), std::get<2>(t)}) check_arg(v >= 0 && v <= 255, name, v, "0 to 255 per channel");
  return {std::uint8_t(std::get<0>(t)), std::uint8_t(std::get<1>(t)), std::uint8_t(std::get<2>(t))};
}

bool has_extension(const std::string& path, const std::string& lower_ext) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == lower_ext;
}

// stylespheres.MissingFileError: a FileNotFoundError, as Python's own open() raises for a missing file,
// and a ValueError, as every other refusal of a file is, so that code catching either works.
PyObject* missing_file_error = nullptr;

// Runs `read` (core's loader, with its refusals) without the GIL. When core refuses the input and
// one of `paths` does not exist, the refusal was a missing file: raise MissingFileError naming it.
template <class Read>
auto read_file_or_raise(std::initializer_list<std::string> paths, Read read) {
  try {
    py::gil_scoped_release release;
    return read();
  } catch (const InputError&) {
    for (const std::string& path : paths) {
      std::error_code ec;
      if (path.empty() || std::filesystem::exists(path, ec)) continue;
      PyErr_SetObject(missing_file_error, py::make_tuple(ENOENT, std::strerror(ENOENT), path).ptr());
      throw py::error_already_set();
    }
    throw;
  }
}

}  // namespace

void bind_core(py::module_& m) {
  py::tuple bases = py::make_tuple(py::handle(PyExc_FileNotFoundError), py::handle(PyExc_ValueError));
  missing_file_error = PyErr_NewExceptionWithDoc("stylespheres.MissingFileError",
                                                 "A file to read does not exist (a FileNotFoundError and a ValueError).",
                                                 bases.ptr(), nullptr);
  if (!missing_file_error) throw py::error_already_set();
  m.attr("MissingFileError") = py::handle(missing_file_error);

  py::class_<StyleAtlas>(m, "Atlas", "A rectified image of a drawn sphere, indexed by camera-space normal (ss::StyleAtlas).")
      .def(py::init<>())
      .def_static(
          "from_image",
          [](const py::object& rgb, std::tuple<double, double, double> disc, int margin,
             std::optional<std::tuple<int, int, int>> background) {
            py::object keep;
            const cv::Mat img = rgb8_in(rgb, "rgb", keep);
            std::optional<cv::Vec3b> bg;
            if (background) bg = to_vec3b(*background, "background");
            py::gil_scoped_release release;
            return StyleAtlas::from_image(img, std::get<0>(disc), std::get<1>(disc), std::get<2>(disc), margin, bg);
          },
          py::arg("rgb"), py::arg("disc"), py::arg("margin") = 16, py::arg("background") = py::none(),
          "An atlas from an HxWx3 uint8 RGB image of a sphere whose disc is disc=(cx, cy, r) in image pixels; "
          "cropped to the disc plus `margin`, background estimated outside the disc unless given.")
      .def_static(
          "load",
          [](const std::string& path, bool allow_image_outside_folder) {
            AtlasLoadOptions o;
            o.allow_image_outside_folder = allow_image_outside_folder;
            return read_file_or_raise({path}, [&] { return load_atlas(path, o); });
          },
          py::arg("path"), py::arg("allow_image_outside_folder") = false, "Reads an atlas JSON and its PNG.")
      .def(
          "save",
          [](const StyleAtlas& a, const std::string& json_path, const py::object& extra, const std::string& image_name) {
            nlohmann::json j = nlohmann::json::object();
            if (!extra.is_none()) {
              const std::string text = py::cast<std::string>(py::module_::import("json").attr("dumps")(extra));
              j = nlohmann::json::parse(text);
              check_arg(j.is_object(), "extra", text.substr(0, 40), "a dict");
            }
            py::gil_scoped_release release;
            save_atlas(json_path, a, j, image_name);
          },
          py::arg("json_path"), py::arg("extra") = py::none(), py::arg("image_name") = "",
          "Writes the JSON and the PNG beside it, atomically; `extra` (a dict) is merged into the JSON.")
      .def("check", &StyleAtlas::check)
      .def_property(
          "rgb", [](const StyleAtlas& a) { return to_array(a.rgb); },
          [](StyleAtlas& a, const py::object& v) {
            py::object keep;
            a.rgb = rgb8_in(v, "rgb", keep).clone();
          },
          "HxWx3 uint8 RGB (a view of the atlas's pixels).")
      .def_property(
          "center", [](const StyleAtlas& a) { return std::make_tuple(a.center.x, a.center.y); },
          [](StyleAtlas& a, std::tuple<double, double> c) { a.center = {std::get<0>(c), std::get<1>(c)}; })
      .def_readwrite("radius", &StyleAtlas::radius)
      .def_readwrite("margin", &StyleAtlas::margin)
      .def_property(
          "background", [](const StyleAtlas& a) { return rgb_tuple(a.background); },
          [](StyleAtlas& a, std::tuple<int, int, int> c) { a.background = to_vec3b(c, "background"); })
      .def_property(
          "surroundings",
          [](const StyleAtlas& a) {
            std::vector<std::tuple<std::string, double>> v;
            for (const RimSector& r : a.surroundings.sectors) v.emplace_back(std::string(to_string(r.kind)), r.outline_px);
            return v;
          },
          [](StyleAtlas& a, const std::vector<std::tuple<std::string, double>>& v) {
            Surroundings s;
            for (const auto& [kind, width] : v) s.sectors.push_back({parse_rim_kind(kind, "surroundings kind"), width});
            s.check();
            a.surroundings = s;
          },
          "What the band outside the rim holds, one (kind, outline_px) per equal sector counter-clockwise from +x "
          "(y up): kinds 'outline', 'paper', 'shadow', 'table-edge', 'backdrop', 'marks'; [] = not known (all clean).")
      .def(
          "override_surroundings",
          [](StyleAtlas& a, const std::string& spec) { override_surroundings(a.surroundings, spec); }, py::arg("spec"),
          "Overrides sectors: 'FROM:TO=KIND[,...]', degrees counter-clockwise from +x with y up (sphere_calibrate "
          "--surroundings).")
      .def_property(
          "paper",
          [](const StyleAtlas& a) -> py::object {
            if (a.paper.empty()) return py::none();
            return to_array(a.paper);
          },
          [](StyleAtlas& a, const py::object& v) {
            if (v.is_none()) {
              a.paper = cv::Mat();
              return;
            }
            py::object keep;
            a.paper = rgb8_in(v, "paper", keep).clone();
          },
          "A clean sample of the paper (HxWx3 uint8 RGB, at the atlas's scale), or None.")
      .def(
          "normal_to_pixel",
          [](const StyleAtlas& a, std::tuple<double, double, double> n, double inset) {
            const cv::Point2d p = a.normal_to_pixel({std::get<0>(n), std::get<1>(n), std::get<2>(n)}, inset);
            return std::make_tuple(p.x, p.y);
          },
          py::arg("n"), py::arg("inset") = 1.0)
      .def(
          "pixel_to_normal",
          [](const StyleAtlas& a, std::tuple<double, double> p, double inset) {
            const cv::Vec3d n = a.pixel_to_normal({std::get<0>(p), std::get<1>(p)}, inset);
            return std::make_tuple(n[0], n[1], n[2]);
          },
          py::arg("p"), py::arg("inset") = 1.0)
      .def("__repr__", [](const StyleAtlas& a) {
        return "Atlas(size=" + std::to_string(a.rgb.cols) + "x" + std::to_string(a.rgb.rows) + ", center=(" +
               std::to_string(a.center.x) + ", " + std::to_string(a.center.y) + "), radius=" + std::to_string(a.radius) +
               ", margin=" + std::to_string(a.margin) + ")";
      });

  py::class_<GBuffer>(m, "GBuffer", "Per-pixel normals, mask and silhouette band of a target (ss::GBuffer).")
      .def_static(
          "from_normals",
          [](const py::object& normals, const py::object& mask, int band) {
            py::object kn, km;
            const cv::Mat n = f32c3_in(normals, "normals", kn), mk = mask_in(mask, "mask", km);
            py::gil_scoped_release release;
            return gbuffer_from_normals(n, mk, band);
          },
          py::arg("normals"), py::arg("mask"), py::arg("band") = kDefaultBand,
          "From HxWx3 float32 camera-space unit normals (x right, y up, z toward the viewer) and an HxW "
          "bool/uint8 mask; computes the silhouette band.")
      .def_static(
          "load",
          [](const std::string& normals_path, const std::string& mask_path, int band, int threads) {
            return read_file_or_raise({normals_path, mask_path},
                                      [&] { return load_gbuffer(normals_path, mask_path, band, threads); });
          },
          py::arg("normals_path"), py::arg("mask_path") = "", py::arg("band") = kDefaultBand, py::arg("threads") = 1,
          "`threads`: 1 reads everything on the calling thread; another count (0 = all cores) reads a mask "
          "file and makes its band on a second thread while the normal map decodes (the same G-buffer).")
      .def("check", &GBuffer::check)
      .def_property_readonly("normals", [](const GBuffer& g) { return to_array(g.normals); }, "HxWx3 float32 (a view)")
      .def_property_readonly("mask", [](const GBuffer& g) { return mask_to_bool(g.mask); }, "HxW bool (a copy)")
      .def_property_readonly("depth", [](const GBuffer& g) { return to_array(g.depth); }, "HxW float32, empty when from files")
      .def_property_readonly("band_distance", [](const GBuffer& g) { return to_array(g.band_distance); })
      .def_property_readonly("nearest", [](const GBuffer& g) { return to_array(g.nearest); }, "HxWx2 int32 (x, y)")
      .def_readonly("band", &GBuffer::band)
      .def_property_readonly("shape", [](const GBuffer& g) { return std::make_tuple(g.mask.rows, g.mask.cols); })
      .def("__repr__", [](const GBuffer& g) {
        return "GBuffer(" + std::to_string(g.mask.cols) + "x" + std::to_string(g.mask.rows) + ", band=" + std::to_string(g.band) + ")";
      });

  m.def(
      "lit_sphere",
      [](const StyleAtlas& atlas, const GBuffer& gb, double inset, std::optional<std::tuple<int, int, int>> background) {
        const cv::Vec3b bg = background ? to_vec3b(*background, "background") : atlas.background;
        cv::Mat out;
        {
          py::gil_scoped_release release;
          out = lit_sphere(atlas, gb, inset, bg);
        }
        return to_array(out);
      },
      py::arg("atlas"), py::arg("gb"), py::arg("inset") = 0.97, py::arg("background") = py::none(),
      "The Lit Sphere image: every object pixel takes the atlas colour at its normal (HxWx3 uint8).");

  // read_image is the name that pairs with write_image; load_image, the same function, stays for
  // the scripts that call it.
  const auto read_image = [](const std::string& path, const std::string& dtype) {
    check_arg(dtype == "uint8" || dtype == "float32", "dtype", dtype, "'uint8' or 'float32'");
    return to_array(read_file_or_raise({path}, [&] { return dtype == "uint8" ? load_rgb8(path) : load_rgb32f(path); }));
  };
  const char* read_image_doc =
      "An image file (PNG, JPEG, BMP; EXR as float32) as HxWx3 RGB, uint8 or float32 in [0, 1]: grey is "
      "replicated, alpha dropped, 16-bit scaled. A missing file raises MissingFileError (a FileNotFoundError); "
      "an empty, truncated, undecodable or over-large one ValueError naming the file.";
  m.def("read_image", read_image, py::arg("path"), py::arg("dtype") = "uint8", read_image_doc);
  m.def("load_image", read_image, py::arg("path"), py::arg("dtype") = "uint8", read_image_doc);
  m.def(
      "load_mask",
      [](const std::string& path) {
        return mask_to_bool(read_file_or_raise({path}, [&] { return load_gray8(path); }));
      },
      py::arg("path"), "A mask image as HxW bool (non-zero = inside); a missing file raises MissingFileError.");
  m.def(
      "write_image",
      [](const std::string& path, const py::object& given) {
        // A SynthResult (or an Atlas) stands for its image, as in metrics.compare.
        const bool holds_image = py::hasattr(given, "rgb") && !py::isinstance<py::array>(given);
        const py::object img = holds_image ? given.attr("rgb") : given;
        py::object keep;
        cv::Mat mat;
        if (py::isinstance<py::array>(img) && py::reinterpret_borrow<py::array>(img).ndim() == 2) {
          mat = mask_in(img, "img", keep);
          if (py::reinterpret_borrow<py::array>(img).dtype().is(py::dtype::of<bool>())) mat = mat * 255;
        } else if (is_rgba_or_16bit(img)) {
          mat = rgba_or_16bit_in(img, "img", keep);
        } else {
          mat = rgb_in(img, "img", keep);
        }
        py::gil_scoped_release release;
        // An 8-bit format would truncate [0, 1] floats to 0 and 1: scale them as read_image does.
        if (mat.depth() == CV_32F && !has_extension(path, ".exr")) mat.convertTo(mat, CV_8U, 255.0);
        write_image(path, mat);
      },
      py::arg("path"), py::arg("img"),
      "Writes HxWx3 RGB, HxWx4 RGBA (uint8), HxWx3 or HxWx4 uint16 (16-bit PNG), an HxW bool/uint8 mask or a "
      "SynthResult's image, atomically (a complete file or none), in the format of the extension: .png, .jpg, "
      ".bmp (float32 in [0, 1] scaled to 8 bits) or .exr (float32 as is). The image's folder must exist.");
  m.def(
      "encode_normals",
      [](const GBuffer& gb, int bits) {
        check_arg(bits == 8 || bits == 16, "bits", bits, "8 or 16");
        return to_array(encode_normals(gb, bits == 8 ? CV_8U : CV_16U));
      },
      py::arg("gb"), py::arg("bits") = 16,
      "The G-buffer's normals as HxWx3 RGB = n * 0.5 + 0.5 in uint16 (or uint8), zero outside the mask: what "
      "analogy_render --dump writes as normals.png and GBuffer.load reads back.");
  m.attr("DEFAULT_BAND") = kDefaultBand;
}

}  // namespace ss::py_bind
