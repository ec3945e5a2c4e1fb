// Bindings of ss::synth: SynthOptions (its attributes from ss::synth::option_fields(), enums as
// their names), OutputOptions (from ss::synth::output_fields()), synthesize, SynthResult, compose.
#include <cstdint>
#include <string>
#include <tuple>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "options.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/synth.hpp"
#ifdef SS_HAVE_ANALOGY
#include "ss/analogy/analogy.hpp"
#endif

namespace ss::py_bind {

namespace {
using ss::synth::Options;
using ss::synth::Result;
}  // namespace

void bind_synth(py::module_& m) {
  auto opts = py::class_<Options>(m, "SynthOptions",
                                  "ss::synth::Options: the same field names, defaults and validation; enums as "
                                  "their names ('coherent', 'targeted', 'envmap', 'full-flann', 'full-exact'). The defaults are the coherent "
                                  "mode; SynthOptions.preset('paper') gives the paper's settings.");
  def_registry(opts, "SynthOptions", ss::synth::option_fields());
  opts.def_static(
      "preset", [](const std::string& name) { return ss::synth::preset(name); }, py::arg("name"),
      "SynthOptions of a named preset: 'coherent' (= SynthOptions(), the default mode) or 'paper' (the paper's "
      "targeted search, window 5). Raises ValueError for other names.");

  auto output = py::class_<ss::synth::OutputOptions>(
      m, "OutputOptions",
      "ss::synth::OutputOptions: what the output image is written on, as analogy_render's --background and "
      "--bit-depth (ss.compose takes the same two values).");
  def_registry(output, "OutputOptions", ss::synth::output_fields());

  py::class_<Result>(m, "SynthResult", "ss::synth::Result; np.asarray(result) is its rgb image.")
      .def_property_readonly("rgb", [](const Result& r) { return to_array(r.rgb); }, "HxWx3 uint8 output")
      .def_property_readonly("initial", [](const Result& r) { return to_array(r.initial); }, "HxWx3 uint8 initial image")
      .def_property_readonly("source", [](const Result& r) { return to_array(r.source); },
                             "HxWx2 int32 atlas (x, y) per pixel, (-1, -1) where none")
      .def_property_readonly("coverage", [](const Result& r) { return mask_to_bool(r.coverage); }, "HxW bool")
      .def_property_readonly(
          "position", [](const Result& r) { return r.position.empty() ? py::object(py::none()) : py::object(to_array(r.position)); },
          "HxWx2 float32 sub-pixel atlas point each copy stands for (sequences), (-1, -1) where none; None for a still")
      .def_property_readonly(
          "anchor", [](const Result& r) { return r.anchor.empty() ? py::object(py::none()) : py::object(to_array(r.anchor)); },
          "HxWx2 float32 window centre where and when each copy was made (sequences); None for a still")
      .def_readonly("kept_pixels", &Result::kept_pixels, "drawn pixels that kept the source carried from the previous frame")
      .def_readonly("init_ms", &Result::init_ms)
      .def_readonly("synthesis_ms", &Result::synthesis_ms)
      .def_readonly("silhouette_ms", &Result::silhouette_ms)
      .def_readonly("object_pixels", &Result::object_pixels)
      .def_readonly("band_pixels", &Result::band_pixels)
      .def(
          "__array__",
          [](const Result& r, const py::object& dtype) {
            py::array a = to_array(r.rgb);
            return dtype.is_none() ? a : a.attr("astype")(dtype).cast<py::array>();
          },
          py::arg("dtype") = py::none());

  // The background as analogy_render's --background and --bit-depth give it (OutputOptions).
  const auto checked_background = [](const std::string& background, std::uint64_t seed, int bit_depth) {
    const ss::synth::OutputOptions output{.background = background, .bit_depth = bit_depth};
    output.check();
    return ss::synth::background_of(output, seed);
  };
  m.def(
      "background_sheet",
      [checked_background](const StyleAtlas& atlas, std::tuple<int, int> shape, const std::string& background,
                      std::uint64_t seed) -> py::object {
        const ss::synth::Background b = checked_background(background, seed, 8);
        cv::Mat sheet;
        {
          py::gil_scoped_release release;
          sheet = ss::synth::background_sheet(atlas, b, cv::Size(std::get<1>(shape), std::get<0>(shape)));
        }
        return sheet.empty() ? py::object(py::none()) : py::object(to_array(sheet));
      },
      py::arg("atlas"), py::arg("shape"), py::arg("background") = "paper", py::arg("seed") = 0,
      "The sheet compose() lays an image of shape (h, w) on: the drawing's paper texture (seeded) or a "
      "flat colour, HxWx3 uint8; None for 'transparent'. It depends only on the atlas, the background, the "
      "seed and the shape: make it once and pass it as compose(..., sheet=) for every frame of that shape "
      "(the paper texture is most of compose's time).");
  m.def(
      "compose",
      [checked_background](const Result& r, const GBuffer& gb, const StyleAtlas& atlas, const std::string& background,
                      std::uint64_t seed, int bit_depth, const py::object& sheet_in, int threads) {
        const ss::synth::Background b = checked_background(background, seed, bit_depth);
        py::object keep;
        const bool given = !sheet_in.is_none();
        const cv::Mat sheet = given ? rgb8_in(sheet_in, "sheet", keep) : cv::Mat();
        cv::Mat out;
        {
          py::gil_scoped_release release;
          out = given ? ss::synth::compose(r, gb.mask, atlas, b, sheet, threads)
                      : ss::synth::compose(r, gb.mask, atlas, b, threads);
        }
        return to_array(out);
      },
      py::arg("result"), py::arg("gb"), py::arg("atlas"), py::arg("background") = "paper", py::arg("seed") = 0,
      py::arg("bit_depth") = 8, py::arg("sheet") = py::none(), py::arg("threads") = 1,
      "The output image as analogy_render writes it: the result on `background` ('paper', 'paper-flat', "
      "'transparent', 'color:#rrggbb'), the band laid on it by its ink opacity; HxWx3, or HxWx4 for transparent; "
      "uint8, or uint16 with bit_depth=16. `sheet`: background_sheet() of the same atlas, background, seed and "
      "the result's shape, made once for many images (the same bytes as without it). `threads`: the rows in bands "
      "on that many threads (1: the calling thread alone, 0: all cores; the same bytes at any count).");
  m.def(
      "paper_texture",
      [](const py::object& sample, std::tuple<int, int> shape, std::uint64_t seed) {
        py::object keep;
        const cv::Mat s = rgb8_in(sample, "sample", keep);
        cv::Mat out;
        {
          py::gil_scoped_release release;
          out = ss::synth::paper_texture(s, cv::Size(std::get<1>(shape), std::get<0>(shape)), seed);
        }
        return to_array(out);
      },
      py::arg("sample"), py::arg("shape"), py::arg("seed") = 0,
      "A paper texture of shape (h, w) from an HxWx3 uint8 sample (random-phase spot noise, seeded).");

#ifdef SS_HAVE_ANALOGY
  m.def(
      "synthesize",
      [](const StyleAtlas& atlas, const GBuffer& gb, const std::optional<Options>& options,
         const std::optional<ss::analogy::Options>& analogy) {
        const Options o = options.value_or(Options{});
        const ss::analogy::Options ao = analogy.value_or(ss::analogy::Options{});
        o.check();
        ao.check();
        py::gil_scoped_release release;
        // As analogy_render: the full-image searches are Image Analogies, the others Style Spheres.
        if (o.search == ss::synth::Search::FullFlann || o.search == ss::synth::Search::FullExact) {
          return ss::analogy::synthesize(atlas, gb, o, ao);
        }
        return ss::synth::synthesize(atlas, gb, o);
      },
      py::arg("atlas"), py::arg("gb"), py::arg("options") = py::none(), py::arg("analogy") = py::none(),
      "Style Spheres synthesis (search 'coherent', the default, 'targeted' or 'envmap'), or full-image Image Analogies for 'full-flann' "
      "and 'full-exact' (with `analogy`, AnalogyOptions). Returns a SynthResult; ss.metrics.compare accepts it "
      "as `out`. The same inputs and seed give the same pixels as analogy_render.");
#else
  m.def(
      "synthesize",
      [](const StyleAtlas& atlas, const GBuffer& gb, const std::optional<Options>& options) {
        const Options o = options.value_or(Options{});
        py::gil_scoped_release release;
        return ss::synth::synthesize(atlas, gb, o);
      },
      py::arg("atlas"), py::arg("gb"), py::arg("options") = py::none(),
      "Style Spheres synthesis (search 'coherent', the default, 'targeted' or 'envmap'; this build has no full-image analogies). "
      "Returns a SynthResult; ss.metrics.compare accepts it as `out`.");
#endif
}

}  // namespace ss::py_bind
