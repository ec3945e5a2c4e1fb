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
  def_registry(o, "AnalogyOptions", ss::analogy::option_fields());
}

}  // namespace ss::py_bind
