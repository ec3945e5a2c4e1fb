// Bindings of ss::render and ss::mesh: Camera (ss::render::CameraOptions) and MeshLoadOptions
// (ss::mesh::LoadOptions), their attributes from the registries, and render(mesh_path, camera,
// band, load), the G-buffer of a mesh file drawn by OSMesa.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "options.hpp"
#include "ss/mesh/load_fields.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera_fields.hpp"
#include "ss/render/renderer.hpp"

namespace ss::py_bind {

void bind_render(py::module_& m) {
  using ss::render::CameraOptions;
  auto cam = py::class_<CameraOptions>(m, "Camera",
                                       "ss::render::CameraOptions: image size, azimuth/elevation in degrees, fov, "
                                       "ortho, fill (the bounding sphere's share of half the smaller side).");
  def_registry(cam, "Camera", ss::render::camera_fields());

  using ss::mesh::LoadOptions;
  auto load = py::class_<LoadOptions>(m, "MeshLoadOptions",
                                      "ss::mesh::LoadOptions: how a mesh file is read (weld, weld_tolerance, "
                                      "normals: the vertex-normal mode angle | area | face, crease_angle_deg).");
  def_registry(load, "MeshLoadOptions", ss::mesh::load_fields());

  m.def(
      "render",
      [](const std::string& mesh_path, const std::optional<CameraOptions>& camera, int band,
         const std::optional<LoadOptions>& load_options) {
        const CameraOptions c = camera.value_or(CameraOptions{});
        const LoadOptions lo = load_options.value_or(LoadOptions{});
        c.check();
        lo.check();
        py::gil_scoped_release release;
        const ss::mesh::Mesh mesh = ss::mesh::load(mesh_path, lo);
        ss::render::Renderer renderer;
        return renderer.render(mesh, c, band);
      },
      py::arg("mesh_path"), py::arg("camera") = py::none(), py::arg("band") = kDefaultBand,
      py::arg("load") = py::none(),
      "Loads a mesh file (obj, off, ply, stl, om; read as `load`, MeshLoadOptions, says) and renders its "
      "GBuffer (normals, mask, depth, band) with OSMesa, as render_gbuffer does.");
}

}  // namespace ss::py_bind
