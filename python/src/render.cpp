// Bindings of ss::render and ss::mesh: Camera (ss::render::CameraOptions, the same fields, defaults
// and validation) and render(mesh_path, camera, band), the G-buffer of a mesh file drawn by OSMesa.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "options.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"

namespace ss::py_bind {

void bind_render(py::module_& m) {
  using ss::render::CameraOptions;
  auto cam = py::class_<CameraOptions>(m, "Camera",
                                       "ss::render::CameraOptions: image size, azimuth/elevation in degrees, fov, "
                                       "ortho, fill (the bounding sphere's share of half the smaller side), roll "
                                       "(degrees the picture turns counter-clockwise).");
  cam.def_readwrite("width", &CameraOptions::width)
      .def_readwrite("height", &CameraOptions::height)
      .def_readwrite("azimuth", &CameraOptions::azimuth)
      .def_readwrite("elevation", &CameraOptions::elevation)
      .def_readwrite("fov", &CameraOptions::fov)
      .def_readwrite("ortho", &CameraOptions::ortho)
      .def_readwrite("fill", &CameraOptions::fill)
      .def_readwrite("roll", &CameraOptions::roll);
  def_options(cam, "Camera", {"width", "height", "azimuth", "elevation", "fov", "ortho", "fill", "roll"});

  m.def(
      "render",
      [](const std::string& mesh_path, const std::optional<CameraOptions>& camera, int band) {
        const CameraOptions c = camera.value_or(CameraOptions{});
        c.check();
        py::gil_scoped_release release;
        const ss::mesh::Mesh mesh = ss::mesh::load(mesh_path);
        ss::render::Renderer renderer;
        return renderer.render(mesh, c, band);
      },
      py::arg("mesh_path"), py::arg("camera") = py::none(), py::arg("band") = kDefaultBand,
      "Loads a mesh file (obj, off, ply, stl, om, gltf, glb, fbx, dae) and renders its GBuffer (normals, mask, depth, band) "
      "with OSMesa, as render_gbuffer does.");
}

}  // namespace ss::py_bind
