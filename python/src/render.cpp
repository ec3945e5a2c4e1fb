// Bindings of ss::render and ss::mesh: Camera (ss::render::CameraOptions) and MeshLoadOptions
// (ss::mesh::LoadOptions), their attributes from the registries, render(mesh_path, camera, band,
// load), the G-buffer of a mesh file drawn by OSMesa, and render_motion, its exact motion to the
// neighbouring frames of a camera step.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "options.hpp"
#include "ss/mesh/load_fields.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera_fields.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/renderer.hpp"

namespace ss::py_bind {

void bind_render(py::module_& m) {
  using ss::render::CameraOptions;
  auto cam = py::class_<CameraOptions>(m, "Camera",
                                       "ss::render::CameraOptions: image size, azimuth/elevation in degrees, fov, "
                                       "ortho, fill (the bounding sphere's share of half the smaller side), roll "
                                       "(degrees the picture turns counter-clockwise).");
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
      "Loads a mesh file (obj, off, ply, stl, om, gltf, glb, fbx, dae; read as `load`, MeshLoadOptions, says) and renders its "
      "GBuffer (normals, mask, depth, band) with OSMesa, as render_gbuffer does.");

  m.def(
      "render_motion",
      [](const std::string& mesh_path, const std::optional<CameraOptions>& camera, double azimuth_step,
         double elevation_step) {
        const CameraOptions c = camera.value_or(CameraOptions{});
        c.check();
        ss::render::NeighbourMotion motion;
        {
          py::gil_scoped_release release;
          const ss::mesh::Mesh mesh = ss::mesh::load(mesh_path);
          ss::render::Renderer renderer;
          ss::render::SurfaceMap surface;
          renderer.render(mesh, ss::render::frame(mesh.bounding_sphere(), c), 0, surface);
          motion = ss::render::motion_to_neighbours(renderer, surface, mesh, c, azimuth_step, elevation_step);
        }
        const auto field = [](const ss::motion::MotionField& f) {
          py::dict d;
          d["motion"] = to_array(f.motion);
          d["disocclusion"] = mask_to_bool(f.disocclusion);
          return d;
        };
        py::dict out;
        out["previous"] = field(motion.previous);
        out["next"] = field(motion.next);
        return out;
      },
      py::arg("mesh_path"), py::arg("camera") = py::none(), py::arg("azimuth_step") = 0.0,
      py::arg("elevation_step") = 0.0,
      "The exact motion of each pixel of the mesh's view to the frames azimuth_step and elevation_step degrees on "
      "('next') and back ('previous'): {'next': {'motion': HxWx2 float32 (dx, dy) px, 'disocclusion': HxW bool}, "
      "'previous': ...}, as render_gbuffer --motion-next/--motion-prev writes them.");
}

}  // namespace ss::py_bind
