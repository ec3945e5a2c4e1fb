// Bindings of ss::render and ss::mesh: Camera (ss::render::CameraOptions) and MeshLoadOptions
// (ss::mesh::LoadOptions), their attributes from the registries, render(mesh_path, camera, band,
// load), the G-buffer of a mesh file drawn by OSMesa, and render_motion, its exact motion to the
// neighbouring frames of a camera step. Mesh (a loaded ss::mesh::Mesh: load_mesh, a frame of a
// MeshSequence) renders without reloading, and exact_motion gives the motion between any two views
// of it (two cameras, or two frames of a mesh sequence).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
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

namespace {

using ss::mesh::Mesh;
using ss::mesh::Sphere;

// One OSMesa context per Python thread, kept for the thread's life: a context costs more to make
// than a small frame costs to draw.
ss::render::Renderer& thread_renderer() {
  thread_local std::unique_ptr<ss::render::Renderer> renderer;
  if (!renderer) renderer = std::make_unique<ss::render::Renderer>();
  return *renderer;
}

py::tuple sphere_to_python(const Sphere& s) {
  return py::make_tuple(py::make_tuple(s.center.x(), s.center.y(), s.center.z()), s.radius);
}

// ((x, y, z), radius), or None for the mesh's own bounding sphere.
Sphere sphere_from_python(const py::object& bounds, const Mesh& mesh) {
  if (bounds.is_none()) return mesh.bounding_sphere();
  const auto t = py::cast<py::tuple>(bounds);
  if (t.size() != 2) throw std::invalid_argument("bounds: expected ((x, y, z), radius) or None");
  const auto c = py::cast<std::array<float, 3>>(t[0]);
  Sphere s;
  s.center = Eigen::Vector3f(c[0], c[1], c[2]);
  s.radius = py::cast<float>(t[1]);
  return s;
}

py::array float_rows(const std::vector<Eigen::Vector3f>& rows) {
  py::array_t<float> a({py::ssize_t(rows.size()), py::ssize_t(3)});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < 3; ++k) v(py::ssize_t(i), k) = rows[i][k];
  return a;
}

py::dict field_to_python(const ss::motion::MotionField& f) {
  py::dict d;
  d["motion"] = to_array(f.motion);
  d["disocclusion"] = mask_to_bool(f.disocclusion);
  return d;
}

}  // namespace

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

  py::class_<Mesh>(m, "Mesh",
                   "A loaded triangle mesh (ss::mesh::Mesh): from load_mesh(path, load) or MeshSequence.frame(i). "
                   "positions and normals are Nx3 float32 copies, triangles Mx3 uint32.")
      .def_property_readonly("positions", [](const Mesh& x) { return float_rows(x.positions); })
      .def_property_readonly("normals", [](const Mesh& x) { return float_rows(x.normals); })
      .def_property_readonly("triangles",
                             [](const Mesh& x) {
                               py::array_t<std::uint32_t> a({py::ssize_t(x.triangles.size()), py::ssize_t(3)});
                               auto v = a.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < x.triangles.size(); ++i)
                                 for (int k = 0; k < 3; ++k) v(py::ssize_t(i), k) = x.triangles[i][std::size_t(k)];
                               return a;
                             })
      .def_property_readonly("source", [](const Mesh& x) { return x.report.source; })
      .def_property_readonly("report", [](const Mesh& x) { return x.report.summary(); }, "one line: counts, edges, what loading did")
      .def("bounding_sphere", [](const Mesh& x) { return sphere_to_python(x.bounding_sphere()); },
           "((x, y, z), radius): the sphere the camera frames");

  m.def(
      "load_mesh",
      [](const std::string& path, const std::optional<LoadOptions>& load_options) {
        const LoadOptions lo = load_options.value_or(LoadOptions{});
        lo.check();
        py::gil_scoped_release release;
        return ss::mesh::load(path, lo);
      },
      py::arg("path"), py::arg("load") = py::none(), "Reads a mesh file as render() does, to render it many times.");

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
      "render",
      [](const Mesh& mesh, const std::optional<CameraOptions>& camera, int band, const py::object& bounds) {
        const CameraOptions c = camera.value_or(CameraOptions{});
        c.check();
        const ss::render::Camera placed = ss::render::frame(sphere_from_python(bounds, mesh), c);
        py::gil_scoped_release release;
        return thread_renderer().render(mesh, placed, band);
      },
      py::arg("mesh"), py::arg("camera") = py::none(), py::arg("band") = kDefaultBand, py::arg("bounds") = py::none(),
      "Renders a loaded Mesh; the camera frames `bounds` ((x, y, z), radius), by default the mesh's own bounding "
      "sphere (a MeshSequence's bounding_sphere() frames every frame alike).");

  m.def(
      "exact_motion",
      [](const Mesh& mesh, const CameraOptions& camera, const CameraOptions& other_camera, const Mesh* other_mesh,
         const py::object& bounds) {
        camera.check();
        other_camera.check();
        const Mesh& other = other_mesh ? *other_mesh : mesh;
        const Sphere here_bounds = sphere_from_python(bounds, mesh), other_bounds = sphere_from_python(bounds, other);
        ss::motion::MotionField field;
        {
          py::gil_scoped_release release;
          ss::render::Renderer& renderer = thread_renderer();
          ss::render::SurfaceMap from, to;
          renderer.render(mesh, ss::render::frame(here_bounds, camera), 0, from);
          renderer.render(other, ss::render::frame(other_bounds, other_camera), 0, to);
          field = ss::render::compute_motion(from, mesh, to, other);
        }
        return field_to_python(field);
      },
      py::arg("mesh"), py::arg("camera"), py::arg("other_camera"), py::arg("other_mesh") = nullptr,
      py::arg("bounds") = py::none(),
      "The exact motion of each pixel of the view of `mesh` by `camera` to the view of `other_mesh` (by default the "
      "same mesh; a mesh sequence's other frame) by `other_camera`: {'motion': HxWx2 float32 (dx, dy) px, "
      "'disocclusion': HxW bool}. Each camera frames `bounds` ((x, y, z), radius), by default its mesh's own "
      "bounding sphere. warp(other_frame, motion, disocclusion) brings the other view's image back to this one.");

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
        py::dict out;
        out["previous"] = field_to_python(motion.previous);
        out["next"] = field_to_python(motion.next);
        return out;
      },
      py::arg("mesh_path"), py::arg("camera") = py::none(), py::arg("azimuth_step") = 0.0,
      py::arg("elevation_step") = 0.0,
      "The exact motion of each pixel of the mesh's view to the frames azimuth_step and elevation_step degrees on "
      "('next') and back ('previous'): {'next': {'motion': HxWx2 float32 (dx, dy) px, 'disocclusion': HxW bool}, "
      "'previous': ...}, as render_gbuffer --motion-next/--motion-prev writes them.");
}

}  // namespace ss::py_bind
