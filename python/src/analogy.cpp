// Bindings of ss::analogy: AnalogyOptions. ss.synthesize (synth.cpp) routes search="full-flann" |
// "full-exact" to ss::analogy::synthesize with them, as analogy_render does.
#include "bindings.hpp"
#include "options.hpp"
#include "ss/analogy/options.hpp"

namespace ss::py_bind {

void bind_analogy(py::module_& m) {
  using ss::analogy::Options;
  auto o = py::class_<Options>(m, "AnalogyOptions",
                               "ss::analogy::Options: the Image Analogies fields not shared with SynthOptions.");
  o.def_readwrite("levels", &Options::levels)
      .def_readwrite("kappa", &Options::kappa)
      .def_readwrite("coarse_patch", &Options::coarse_patch)
      .def_readwrite("flann_trees", &Options::flann_trees)
      .def_readwrite("flann_checks", &Options::flann_checks)
      .def_readwrite("guide_weight", &Options::guide_weight)
      .def_readwrite("remap_luminance", &Options::remap_luminance);
  def_options(o, "AnalogyOptions",
              {"levels", "kappa", "coarse_patch", "flann_trees", "flann_checks", "guide_weight", "remap_luminance"});
}

}  // namespace ss::py_bind
