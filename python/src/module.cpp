// The stylespheres Python module: numpy in and out, the Options structs as classes with the same
// field names, C++ std::invalid_argument (and ss::InputError) as ValueError with the C++ message,
// the GIL released around long work. See python/README.md.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "ss/core/check.hpp"

namespace py = pybind11;

PYBIND11_MODULE(stylespheres, m) {
  m.doc() = "Style Spheres: render 3D models in the style of a drawing of a sphere (Roy & Humphreys).";
  // pybind11 already maps std::invalid_argument (and so ss::InputError) to ValueError with the
  // message; an interrupted run becomes KeyboardInterrupt.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ss::Cancelled& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
  ss::py_bind::bind_core(m);
  py::module_ metrics = m.def_submodule("metrics", "Image and source-map measures (ss::metrics).");
  ss::py_bind::bind_metrics(metrics);
  // `import stylespheres.metrics` works too.
  py::module_::import("sys").attr("modules")["stylespheres.metrics"] = metrics;
#ifdef SS_HAVE_PROCEDURAL
  py::module_ procedural = m.def_submodule("procedural", "Styles with ground truth and analytic targets (ss::procedural).");
  ss::py_bind::bind_procedural(procedural);
  py::module_::import("sys").attr("modules")["stylespheres.procedural"] = procedural;
#endif
#ifdef SS_HAVE_MOTION
  ss::py_bind::bind_motion(m);
#endif
#ifdef SS_HAVE_VIDEO
  ss::py_bind::bind_video(m);
#endif
#ifdef SS_HAVE_RENDER
  ss::py_bind::bind_render(m);
  ss::py_bind::bind_mesh(m);
  ss::py_bind::bind_sequence(m);
#endif
#ifdef SS_HAVE_CALIB
  ss::py_bind::bind_calib(m);
#endif
#ifdef SS_HAVE_ANALOGY
  ss::py_bind::bind_analogy(m);
#endif
#ifdef SS_HAVE_SYNTH
  ss::py_bind::bind_synth(m);
#endif
#ifdef SS_HAVE_SEQUENCE
  ss::py_bind::bind_animation(m);
#endif
}
