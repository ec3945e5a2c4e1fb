// Bindings of ss::mesh: Mesh, a renderable mesh in memory, read from a file (Mesh.load) or built
// from arrays of points and polygons (Mesh.from_polygons: what a host program such as Blender
// holds), through the same checks, triangulation, welding and normals as a file. MeshLoadOptions
// is bound beside the render functions that take it (render.cpp).
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ss/core/check.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/mesh/sequence.hpp"

namespace ss::py_bind {

namespace {

using ss::mesh::LoadOptions;
using ss::mesh::Mesh;

// An N x cols array of T (converted once if it is another numeric type), or 1-D for cols == 0.
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> table_in(const py::handle& obj, const char* name, int cols,
                                                                     const char* expected) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) fail_arg(name, std::string(py::str(py::type::of(obj).attr("__name__"))), expected);
  const bool ok = cols == 0 ? a.ndim() == 1 : (a.ndim() == 2 && a.shape(1) == cols);
  if (!ok) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    fail_arg(std::string(name) + " shape", shape + (a.ndim() == 1 ? ",)" : ")"), expected);
  }
  return a;
}

template <class T, std::size_t N>
py::array rows_out(const std::vector<std::array<T, N>>& rows) {
  py::array_t<T> out({py::ssize_t(rows.size()), py::ssize_t(N)});
  if (!rows.empty()) std::memcpy(out.mutable_data(), rows.data(), rows.size() * sizeof(rows[0]));
  return out;
}

py::array points_out(const std::vector<Eigen::Vector3f>& points) {
  py::array_t<float> out({py::ssize_t(points.size()), py::ssize_t(3)});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) v(py::ssize_t(i), k) = points[i][k];
  return out;
}

py::dict report_dict(const ss::mesh::MeshReport& r) {
  py::dict d;
  d["source"] = r.source;
  d["input_vertices"] = r.input_vertices;
  d["input_faces"] = r.input_faces;
  d["vertices"] = r.vertices;
  d["faces"] = r.faces;
  d["triangulated_polygons"] = r.triangulated_polygons;
  d["welded_vertices"] = r.welded_vertices;
  d["unreferenced_vertices"] = r.unreferenced_vertices;
  d["degenerate_dropped"] = r.degenerate_dropped;
  d["boundary_edges"] = r.boundary_edges;
  d["nonmanifold_edges"] = r.nonmanifold_edges;
  d["misoriented_edges"] = r.misoriented_edges;
  d["render_vertices"] = r.render_vertices;
  d["closed"] = r.closed;
  d["inverted_components_flipped"] = r.inverted_components_flipped;
  d["summary"] = r.summary();
  return d;
}

// A polygon soup from a host program's arrays (copied).
ss::mesh::PolygonSoup soup_in(const py::object& points, const py::object& face_sizes, const py::object& face_indices) {
  const auto p = table_in<float>(points, "points", 3, "an Nx3 float32 array of positions");
  const auto sizes = table_in<std::uint32_t>(face_sizes, "face_sizes", 0, "a 1-D array of corner counts");
  const auto corners = table_in<std::int64_t>(face_indices, "face_indices", 0, "a 1-D array of point indices");
  ss::mesh::PolygonSoup soup;
  soup.points.resize(std::size_t(p.shape(0)));
  std::memcpy(static_cast<void*>(soup.points.data()), p.data(), soup.points.size() * sizeof(Eigen::Vector3f));
  soup.face_sizes.assign(sizes.data(), sizes.data() + sizes.shape(0));
  soup.face_indices.assign(corners.data(), corners.data() + corners.shape(0));
  return soup;
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<Mesh>(m, "Mesh",
                   "ss::mesh::Mesh: render vertices (positions, unit normals), counter-clockwise triangles and "
                   "the report of what building it found. Made by Mesh.load or Mesh.from_polygons.")
      .def_static(
          "load",
          [](const std::string& path, const std::optional<LoadOptions>& load) {
            const LoadOptions lo = load.value_or(LoadOptions{});
            lo.check();
            py::gil_scoped_release release;
            return ss::mesh::load(path, lo);
          },
          py::arg("path"), py::arg("load") = py::none(),
          "Reads a mesh file (obj, off, ply, stl, om, gltf, glb, fbx, dae) as `load` (MeshLoadOptions) says, as "
          "ss.render and analogy_render do.")
      .def_static(
          "from_polygons",
          [](const py::object& points, const py::object& face_sizes, const py::object& face_indices,
             const std::optional<LoadOptions>& load, const std::string& source) {
            const LoadOptions lo = load.value_or(LoadOptions{});
            lo.check();
            const ss::mesh::PolygonSoup soup = soup_in(points, face_sizes, face_indices);
            py::gil_scoped_release release;
            return ss::mesh::build(soup, lo, source);
          },
          py::arg("points"), py::arg("face_sizes"), py::arg("face_indices"), py::arg("load") = py::none(),
          py::arg("source") = "arrays",
          "A mesh from arrays, built as a file holding them would be: `points` Nx3 float32 positions, "
          "`face_sizes` the corner count of each polygon, `face_indices` their point indices (0-based), "
          "concatenated. The same checks, fan triangulation, welding, normals and report as Mesh.load "
          "(`load`, MeshLoadOptions); `source` names the mesh in messages. An OBJ of the same points "
          "(written exactly) and faces loads as the same mesh.")
      .def_property_readonly("positions", [](const Mesh& x) { return points_out(x.positions); },
                             "Vx3 float32 render-vertex positions (a copy)")
      .def_property_readonly("normals", [](const Mesh& x) { return points_out(x.normals); },
                             "Vx3 float32 unit vertex normals (a copy)")
      .def_property_readonly("triangles", [](const Mesh& x) { return rows_out(x.triangles); },
                             "Tx3 uint32 indices into positions, counter-clockwise from outside (a copy)")
      .def_property_readonly("report", [](const Mesh& x) { return report_dict(x.report); },
                             "What building found: counts, closed, summary (ss::mesh::MeshReport)")
      .def("bounding_sphere",
           [](const Mesh& x) {
             const ss::mesh::Sphere s = x.bounding_sphere();
             return py::make_tuple(py::make_tuple(s.center.x(), s.center.y(), s.center.z()), s.radius);
           },
           "((cx, cy, cz), radius): the centre of the bounding box and the largest distance from it to a vertex.")
      .def("__repr__", [](const Mesh& x) { return "Mesh(" + x.report.summary() + ")"; });

  using ss::mesh::DeformingMesh;
  py::class_<DeformingMesh>(m, "DeformingMesh",
                            "A deforming mesh given one frame at a time (ss::mesh::DeformingMesh: what a host "
                            "program such as Blender evaluates frame after frame). The first frame is built as "
                            "Mesh.from_polygons builds it; a later frame with the same number of points and the same "
                            "faces keeps that build's render vertices and triangles (welding, creases and dropped "
                            "faces decided once, as a mesh sequence decides them), so that the exact motion between "
                            "frames is defined; other points or faces build anew (`rebuilt`).")
      .def(py::init([](const std::optional<LoadOptions>& load) { return DeformingMesh(load.value_or(LoadOptions{})); }),
           py::arg("load") = py::none())
      .def(
          "frame",
          [](DeformingMesh& d, const py::object& points, const py::object& face_sizes, const py::object& face_indices,
             const std::string& source) {
            const ss::mesh::PolygonSoup soup = soup_in(points, face_sizes, face_indices);
            py::gil_scoped_release release;
            return d.frame(soup, source);
          },
          py::arg("points"), py::arg("face_sizes"), py::arg("face_indices"), py::arg("source") = "arrays",
          "The next frame's Mesh from arrays as Mesh.from_polygons takes them.")
      .def_property_readonly("rebuilt", &DeformingMesh::rebuilt,
                             "whether the latest frame was built anew (the first, or other points or faces)");
}

}  // namespace ss::py_bind
