// One binding file per C++ module; module.cpp calls each.
#pragma once

#include <pybind11/pybind11.h>

namespace ss::py_bind {

namespace py = pybind11;

void bind_core(py::module_& m);
void bind_metrics(py::module_& m);  // as the submodule stylespheres.metrics
#ifdef SS_HAVE_SYNTH
void bind_synth(py::module_& m);
#endif
#ifdef SS_HAVE_PROCEDURAL
void bind_procedural(py::module_& m);  // as the submodule stylespheres.procedural
#endif
#ifdef SS_HAVE_MOTION
void bind_motion(py::module_& m);
#endif
#ifdef SS_HAVE_VIDEO
void bind_video(py::module_& m);
#endif
#ifdef SS_HAVE_RENDER
void bind_render(py::module_& m);
void bind_mesh(py::module_& m);
void bind_sequence(py::module_& m);  // after bind_mesh: MeshSequence.frame returns its Mesh
void bind_calib(py::module_& m);
#endif
#ifdef SS_HAVE_SEQUENCE
void bind_animation(py::module_& m);  // after bind_synth and bind_render: it returns their types
#endif
#ifdef SS_HAVE_ANALOGY
void bind_analogy(py::module_& m);  // before bind_synth: synthesize takes AnalogyOptions
#endif

}  // namespace ss::py_bind
