// Bindings of ss::metrics as stylespheres.metrics.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "options.hpp"
#include "ss/core/core.hpp"
#include "ss/metrics/metrics.hpp"

namespace ss::py_bind {

namespace {

using namespace ss::metrics;

py::dict to_dict(const nlohmann::json& j);

py::object to_py(const nlohmann::json& v) {
  if (v.is_object()) return to_dict(v);
  if (v.is_null()) return py::none();
  if (v.is_number_integer()) return py::int_(v.get<std::int64_t>());
  if (v.is_number()) return py::float_(v.get<double>());
  return py::str(v.dump());
}

py::dict to_dict(const nlohmann::json& j) {
  py::dict d;
  for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_py(it.value());
  return d;
}

// Two images and the region they are compared over, as the metrics take them; the kept objects
// hold any converted arrays alive while the GIL is released.
struct ComparedImages {
  py::object keep[3];
  cv::Mat a, b, region;
  ComparedImages(const py::object& a_in, const char* a_name, const py::object& b_in, const char* b_name,
                 const py::object& region_in) {
    a = rgb_in(a_in, a_name, keep[0]);
    b = rgb_in(b_in, b_name, keep[1]);
    region = mask_in(region_in, "region", keep[2]);
  }
};

// TextureDistance and TextureStats name their two figures alike.
template <class Figures>
py::dict texture_dict(const Figures& f) {
  py::dict out;
  out["band_energy"] = f.band_energy;
  out["orientation"] = f.orientation;
  return out;
}

// Region and G-buffer from what a script has at hand: a GBuffer, or a mask (band computed here).
GBuffer gbuffer_arg(const py::object& where, int band) {
  if (py::isinstance<GBuffer>(where)) return py::cast<GBuffer>(where);
  py::object keep;
  const cv::Mat mask = mask_in(where, "mask", keep);
  return gbuffer_from_mask(mask, band);
}

}  // namespace

void bind_metrics(py::module_& m) {
  auto tone = py::class_<ToneOptions>(m, "ToneOptions", "ss::metrics::ToneOptions");
  tone.def_readwrite("sigma", &ToneOptions::sigma);
  def_options(tone, "ToneOptions", {"sigma"});

  auto texture = py::class_<TextureOptions>(m, "TextureOptions", "ss::metrics::TextureOptions");
  texture.def_readwrite("scales", &TextureOptions::scales).def_readwrite("orientation_bins", &TextureOptions::orientation_bins);
  def_options(texture, "TextureOptions", {"scales", "orientation_bins"});

  auto patches = py::class_<PatchDistanceOptions>(m, "PatchDistanceOptions", "ss::metrics::PatchDistanceOptions");
  patches.def_readwrite("patch", &PatchDistanceOptions::patch)
      .def_readwrite("projections", &PatchDistanceOptions::projections)
      .def_readwrite("max_patches", &PatchDistanceOptions::max_patches)
      .def_readwrite("seed", &PatchDistanceOptions::seed);
  def_options(patches, "PatchDistanceOptions", {"patch", "projections", "max_patches", "seed"});

  auto ssim_o = py::class_<SsimOptions>(m, "SsimOptions", "ss::metrics::SsimOptions");
  ssim_o.def_readwrite("sigma", &SsimOptions::sigma).def_readwrite("k1", &SsimOptions::k1).def_readwrite("k2", &SsimOptions::k2);
  def_options(ssim_o, "SsimOptions", {"sigma", "k1", "k2"});

  auto compare_o = py::class_<CompareOptions>(m, "CompareOptions", "ss::metrics::CompareOptions");
  compare_o.def_readwrite("tone", &CompareOptions::tone)
      .def_readwrite("texture", &CompareOptions::texture)
      .def_readwrite("patches", &CompareOptions::patches)
      .def_readwrite("ssim", &CompareOptions::ssim);
  def_options(compare_o, "CompareOptions", {"tone", "texture", "patches", "ssim"});

  py::class_<SourceStats>(m, "SourceStats", "ss::metrics::SourceStats")
      .def_readonly("pixels", &SourceStats::pixels)
      .def_readonly("mean_run_length", &SourceStats::mean_run_length)
      .def_readonly("atlas_share", &SourceStats::atlas_share)
      .def_readonly("coherent_pairs", &SourceStats::coherent_pairs)
      .def_readonly("seam_pairs", &SourceStats::seam_pairs)
      .def_readonly("coherent_jump", &SourceStats::coherent_jump)
      .def_readonly("seam_jump", &SourceStats::seam_jump)
      .def_readonly("seam_contrast", &SourceStats::seam_contrast);

  py::class_<RegionScores>(m, "RegionScores", "ss::metrics::RegionScores")
      .def_readonly("pixels", &RegionScores::pixels)
      .def_readonly("tone_error", &RegionScores::tone_error)
      .def_readonly("darkening", &RegionScores::darkening)
      .def_readonly("band_energy_distance", &RegionScores::band_energy_distance)
      .def_readonly("orientation_distance", &RegionScores::orientation_distance)
      .def_readonly("patch_distance", &RegionScores::patch_distance)
      .def_readonly("psnr", &RegionScores::psnr)
      .def_readonly("ssim", &RegionScores::ssim)
      .def_readonly("source", &RegionScores::source, "SourceStats, or None without a source map")
      .def("to_dict", [](const RegionScores& r) { return to_dict(to_json(r)); }, "Plain dict; NaN and inf become None.");

  py::class_<Scores>(m, "Scores", "ss::metrics::Scores: the object and the silhouette band, measured separately.")
      .def_readonly("object", &Scores::object)
      .def_readonly("band", &Scores::band)
      .def("to_dict", [](const Scores& s) { return to_dict(to_json(s)); })
      .def("__repr__", [](const Scores& s) { return "Scores(" + to_json(s).dump() + ")"; });

  m.def(
      "compare",
      [](const py::object& out, const py::object& truth, const py::object& where, int band, const py::object& source,
         const std::optional<StyleAtlas>& atlas, const std::optional<CompareOptions>& options) {
        py::object ko, kt, ks;
        // A synthesis result stands for its image and, unless given, its source map.
        py::object out_img = out, src = source;
        if (py::hasattr(out, "rgb") && py::hasattr(out, "source") && !py::isinstance<py::array>(out)) {
          out_img = out.attr("rgb");
          if (src.is_none()) src = out.attr("source");
        }
        const cv::Mat a = rgb_in(out_img, "out", ko), b = rgb_in(truth, "truth", kt);
        const GBuffer gb = gbuffer_arg(where, band);
        const CompareOptions o = options ? *options : CompareOptions{};
        cv::Mat s;
        if (!src.is_none()) s = source_in(src, "source", ks);
        if (s.empty() && atlas) fail_arg("atlas", "given", "a source map to go with it");
        py::gil_scoped_release release;
        if (s.empty()) return compare(a, b, gb, o);
        return compare(a, b, gb, s, atlas ? atlas_domain(*atlas) : cv::Mat(), o);
      },
      py::arg("out"), py::arg("truth"), py::arg("mask"), py::arg("band") = kDefaultBand, py::arg("source") = py::none(),
      py::arg("atlas") = py::none(), py::arg("options") = py::none(),
      "Every measure inside the object and in its silhouette band. `mask` is an HxW bool/uint8 mask (the band "
      "of `band` px is computed) or a GBuffer (its own band). `out` may be a SynthResult (its source map is then "
      "used). With `atlas`, the source statistics include atlas_share.");

  m.def(
      "tone_error",
      [](const py::object& a, const py::object& b, const py::object& region, const std::optional<ToneOptions>& o) {
        const ComparedImages in(a, "a", b, "b", region);
        py::gil_scoped_release release;
        return tone_error(in.a, in.b, in.region, o.value_or(ToneOptions{}));
      },
      py::arg("a"), py::arg("b"), py::arg("region"), py::arg("options") = py::none());
  m.def(
      "darkening",
      [](const py::object& out, const py::object& reference, const py::object& region, const std::optional<ToneOptions>& o) {
        const ComparedImages in(out, "out", reference, "reference", region);
        py::gil_scoped_release release;
        return darkening(in.a, in.b, in.region, o.value_or(ToneOptions{}));
      },
      py::arg("out"), py::arg("reference"), py::arg("region"), py::arg("options") = py::none(),
      "Mean over the region of how much darker `out` is than `reference`, blurred as tone_error blurs.");
  m.def(
      "texture_distance",
      [](const py::object& a, const py::object& b, const py::object& region, const std::optional<TextureOptions>& o) {
        const ComparedImages in(a, "a", b, "b", region);
        TextureDistance d;
        {
          py::gil_scoped_release release;
          d = texture_distance(in.a, in.b, in.region, o.value_or(TextureOptions{}));
        }
        return texture_dict(d);
      },
      py::arg("a"), py::arg("b"), py::arg("region"), py::arg("options") = py::none(),
      "{'band_energy': mean |log energy ratio| over scales, 'orientation': histogram total variation}");
  m.def(
      "texture_stats",
      [](const py::object& a, const py::object& region, const std::optional<TextureOptions>& o) {
        py::object k1, k2;
        const cv::Mat ma = rgb_in(a, "a", k1), r = mask_in(region, "region", k2);
        TextureStats s;
        {
          py::gil_scoped_release release;
          s = texture_stats(ma, r, o.value_or(TextureOptions{}));
        }
        return texture_dict(s);
      },
      py::arg("a"), py::arg("region"), py::arg("options") = py::none());
  m.def(
      "sliced_wasserstein",
      [](const py::object& a, const py::object& region_a, const py::object& b, const py::object& region_b,
         const std::optional<PatchDistanceOptions>& o) {
        py::object k1, k2, k3, k4;
        const cv::Mat ma = rgb_in(a, "a", k1), ra = mask_in(region_a, "region_a", k2);
        const cv::Mat mb = rgb_in(b, "b", k3), rb = mask_in(region_b, "region_b", k4);
        py::gil_scoped_release release;
        return sliced_wasserstein(ma, ra, mb, rb, o.value_or(PatchDistanceOptions{}));
      },
      py::arg("a"), py::arg("region_a"), py::arg("b"), py::arg("region_b"), py::arg("options") = py::none(),
      "Sliced Wasserstein distance between the patch sets of two regions (luminance levels).");
  m.def(
      "psnr",
      [](const py::object& a, const py::object& b, const py::object& region) {
        const ComparedImages in(a, "a", b, "b", region);
        py::gil_scoped_release release;
        return psnr(in.a, in.b, in.region);
      },
      py::arg("a"), py::arg("b"), py::arg("region"));
  m.def(
      "ssim",
      [](const py::object& a, const py::object& b, const py::object& region, const std::optional<SsimOptions>& o) {
        const ComparedImages in(a, "a", b, "b", region);
        py::gil_scoped_release release;
        return ssim(in.a, in.b, in.region, o.value_or(SsimOptions{}));
      },
      py::arg("a"), py::arg("b"), py::arg("region"), py::arg("options") = py::none());
  m.def(
      "ssim_map",
      [](const py::object& a, const py::object& b, const std::optional<SsimOptions>& o) {
        py::object k1, k2;
        const cv::Mat ma = rgb_in(a, "a", k1), mb = rgb_in(b, "b", k2);
        cv::Mat map;
        {
          py::gil_scoped_release release;
          map = ssim_map(ma, mb, o.value_or(SsimOptions{}));
        }
        return to_array(map);
      },
      py::arg("a"), py::arg("b"), py::arg("options") = py::none());
  m.def(
      "source_stats",
      [](const py::object& source, const py::object& rgb, const py::object& region, const std::optional<StyleAtlas>& atlas) {
        py::object k1, k2, k3;
        const cv::Mat s = source_in(source, "source", k1), img = rgb_in(rgb, "rgb", k2), r = mask_in(region, "region", k3);
        py::gil_scoped_release release;
        return source_stats(s, img, r, atlas ? atlas_domain(*atlas) : cv::Mat());
      },
      py::arg("source"), py::arg("rgb"), py::arg("region"), py::arg("atlas") = py::none());
  m.def("atlas_domain", [](const StyleAtlas& a) { return mask_to_bool(atlas_domain(a)); }, py::arg("atlas"),
        "HxW bool over the atlas: the disc plus its margin.");
  m.def("object_region", [](const GBuffer& gb) { return mask_to_bool(object_region(gb)); }, py::arg("gb"));
  m.def("band_region", [](const GBuffer& gb) { return mask_to_bool(band_region(gb)); }, py::arg("gb"));
  m.def(
      "load_source_map", [](const std::string& path) { return to_array(load_source_map(path)); }, py::arg("path"),
      "HxWx2 int32 (x, y), (-1, -1) where none, from the 16-bit PNG form of analogy_render --dump (R = x, G = y, B = 65535).");
  m.def(
      "save_source_map",
      [](const std::string& path, const py::object& source) {
        py::object k;
        const cv::Mat s = source_in(source, "source", k);
        py::gil_scoped_release release;
        save_source_map(path, s);
      },
      py::arg("path"), py::arg("source"));
}

}  // namespace ss::py_bind
