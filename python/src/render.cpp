// Bindings of ss::render: Camera (ss::render::CameraOptions) and MeshLoadOptions
// (ss::mesh::LoadOptions), their attributes from the registries, render(mesh_path, camera, band,
// load), the G-buffer of a mesh file drawn by OSMesa, and render_motion, its exact motion to the
// neighbouring frames of a camera step. CameraMatrices and PlacedCamera (ss::render::Camera) are
// cameras given by their matrices (another program's) or framed; render(Mesh, camera) draws a mesh
// in memory (ss.Mesh, mesh.cpp: a file, arrays, a frame of a MeshSequence) with either, and
// exact_motion gives the motion between any two views of it (two cameras, or two frames of a mesh
// sequence).
#include <array>
#include <memory>
#include <optional>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "options.hpp"
#include "ss/core/check.hpp"
#include "ss/mesh/load_fields.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera_fields.hpp"
#include "ss/render/camera_matrices.hpp"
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

py::dict field_to_python(const ss::motion::MotionField& f) {
  py::dict d;
  d["motion"] = to_array(f.motion);
  d["disocclusion"] = mask_to_bool(f.disocclusion);
  return d;
}


// A 4x4 matrix from anything numpy reads as one (nested lists, a float32 array, Blender's Matrix).
Eigen::Matrix4d matrix_in(const py::handle& obj, const char* name) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    fail_arg(name, std::string(py::str(py::repr(obj))).substr(0, 80), "a 4x4 matrix");
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a.at(r, c);
  return m;
}

void bind_cameras(py::module_& m) {
  using ss::render::Camera;
  using ss::render::CameraMatrices;
  py::class_<CameraMatrices>(m, "CameraMatrices",
                             "ss::render::CameraMatrices: an image size and OpenGL view (world to camera, rigid) and "
                             "projection (camera to clip space, perspective or orthographic) matrices, as another "
                             "program hands its camera over; the file form is what analogy_render --camera-matrix "
                             "reads (modules/render/README.md).")
      .def(py::init([](int width, int height, const py::object& view, const py::object& projection) {
             return CameraMatrices{width, height, matrix_in(view, "view"), matrix_in(projection, "projection")};
           }),
           py::arg("width"), py::arg("height"), py::arg("view"), py::arg("projection"))
      .def_readwrite("width", &CameraMatrices::width)
      .def_readwrite("height", &CameraMatrices::height)
      .def_property(
          "view", [](const CameraMatrices& c) { return Eigen::Matrix4d(c.view); },
          [](CameraMatrices& c, const py::object& v) { c.view = matrix_in(v, "view"); }, "4x4 float64, world to camera")
      .def_property(
          "projection", [](const CameraMatrices& c) { return Eigen::Matrix4d(c.projection); },
          [](CameraMatrices& c, const py::object& v) { c.projection = matrix_in(v, "projection"); },
          "4x4 float64, camera to clip space")
      .def_static(
          "load", [](const std::string& path) { return ss::render::read_camera_matrices(path); }, py::arg("path"),
          "Reads the JSON file (ValueError naming the file when it is not one).")
      .def(
          "save", [](const CameraMatrices& c, const std::string& path) { ss::render::write_camera_matrices(path, c); },
          py::arg("path"), "Writes the JSON file atomically; read back, it gives the same bits.")
      .def("__repr__", [](const CameraMatrices& c) {
        return "CameraMatrices(" + std::to_string(c.width) + "x" + std::to_string(c.height) + ")";
      });

  const auto vec = [](const Eigen::Vector3d& v) { return py::make_tuple(v.x(), v.y(), v.z()); };
  py::class_<Camera>(m, "PlacedCamera",
                     "ss::render::Camera: a camera placed in the world, framed for a mesh (PlacedCamera.frame) or "
                     "given by matrices (PlacedCamera.from_matrices); what ss.render(Mesh, camera) draws with.")
      .def_static(
          "from_matrices", [](const CameraMatrices& c) { return ss::render::camera_from_matrices(c); }, py::arg("matrices"),
          "The camera the matrices describe; ValueError naming the matrix for a scaled or mirrored view, a "
          "projection that is neither perspective nor orthographic, skew, non-square pixels or a bad clip range.")
      .def_static(
          "frame",
          [](const ss::mesh::Mesh& mesh, const std::optional<ss::render::CameraOptions>& options) {
            return ss::render::frame(mesh.bounding_sphere(), options.value_or(ss::render::CameraOptions{}));
          },
          py::arg("mesh"), py::arg("options") = py::none(),
          "The camera ss.render(mesh_path, options) frames the mesh with (Camera: azimuth, elevation, fill, ...).")
      .def_readonly("width", &Camera::width)
      .def_readonly("height", &Camera::height)
      .def_readonly("ortho", &Camera::ortho)
      .def_property_readonly("eye", [vec](const Camera& c) { return vec(c.eye); })
      .def_property_readonly("right", [vec](const Camera& c) { return vec(c.right); })
      .def_property_readonly("up", [vec](const Camera& c) { return vec(c.up); })
      .def_property_readonly("back", [vec](const Camera& c) { return vec(c.back); }, "toward the viewer")
      .def_readonly("near", &Camera::near)
      .def_readonly("far", &Camera::far)
      .def_readonly("focal", &Camera::focal, "perspective: px per unit of x/z; orthographic: px per world unit")
      .def_property_readonly("shift", [](const Camera& c) { return py::make_tuple(c.shift.x(), c.shift.y()); },
                             "(x right, y down) px from the image centre to where the view axis meets it")
      .def("matrices", [](const Camera& c) { return ss::render::matrices_of(c); }, "Its CameraMatrices (float, widened).")
      .def(
          "project",
          [](const Camera& c, const py::object& points) {
            auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
            if (!p || p.ndim() != 2 || p.shape(1) != 3) fail_arg("points", "not an Nx3 array", "an Nx3 array of world points");
            py::array_t<double> out({p.shape(0), py::ssize_t(2)});
            auto in = p.unchecked<2>();
            auto o = out.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < p.shape(0); ++i) {
              const Eigen::Vector2d q = c.project({in(i, 0), in(i, 1), in(i, 2)});
              o(i, 0) = q.x();
              o(i, 1) = q.y();
            }
            return out;
          },
          py::arg("points"), "Nx2 pixel coordinates (x right, y down, pixel centres at integers) of Nx3 world points.")
      .def("__repr__", [](const Camera& c) {
        return "PlacedCamera(" + std::to_string(c.width) + "x" + std::to_string(c.height) + (c.ortho ? ", ortho" : ", perspective") + ")";
      });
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
  bind_cameras(m);
  m.def(
      "render",
      [](const Mesh& mesh, const ss::render::Camera& camera, int band) {
        py::gil_scoped_release release;
        return thread_renderer().render(mesh, camera, band);
      },
      py::arg("mesh"), py::arg("camera"), py::arg("band") = kDefaultBand,
      "Renders a Mesh with a PlacedCamera (given by matrices, or framed): the GBuffer analogy_render draws with "
      "--camera-matrix for the same camera.");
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
