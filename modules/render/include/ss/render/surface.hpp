// Which triangle each pixel of a render shows, and where on it: the G-buffer's extension from
// which the exact motion to any other camera or vertex set is computed (ss/render/motion.hpp).
//
// The triangle is the one OpenGL drew at the pixel centre (its index in mesh.triangles); the
// barycentric coordinates are those of the pixel centre's ray (Camera::ray) on that triangle, in
// double precision, so the point lies on the ray. Near an edge the rasteriser's fixed-point
// coverage may give a pixel centre to the neighbouring triangle; the point then lies on that
// triangle's plane a little past its edge (under 0.05 px in the image in the tests). With another
// vertex set for the same triangles (a mesh sequence's next frame), the same coordinates give the
// same surface point moved with its vertices.
#pragma once

#include <opencv2/core.hpp>

#include "ss/mesh/mesh.hpp"
#include "ss/render/camera.hpp"

namespace ss::render {

struct SurfaceMap {
  cv::Mat triangle;     // CV_32SC1: index into mesh.triangles; -1 where no triangle (the GBuffer's mask is 0)
  cv::Mat barycentric;  // CV_32FC2 (b1, b2): the point is (1 - b1 - b2) p0 + b1 p1 + b2 p2 of the triangle's corners
  Camera camera;        // the camera the map was rendered with

  cv::Size size() const { return triangle.size(); }
};

// The surface point of one pixel with `mesh`'s positions; the pixel must show a triangle.
Eigen::Vector3d surface_point(const SurfaceMap& surface, const mesh::Mesh& mesh, int x, int y);

// The world point each pixel shows (CV_32FC3; NaN where no triangle), with `mesh`'s positions: the
// mesh the map was rendered from, or another vertex set for the same triangles. Throws
// std::invalid_argument if the map names a triangle the mesh does not have.
cv::Mat surface_points(const SurfaceMap& surface, const mesh::Mesh& mesh);

}  // namespace ss::render
