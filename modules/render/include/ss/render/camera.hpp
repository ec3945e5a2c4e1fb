// The camera: it frames a mesh's bounding sphere, turned by azimuth and elevation.
//
// World axes are the mesh file's: y up. At azimuth 0 and elevation 0 the camera looks down -z
// from the +z side, so camera space equals world space (x right, y up, z toward the viewer).
// Positive azimuth swings the camera counter-clockwise seen from above (towards +x: at 90 it
// looks at the mesh's +x side); positive elevation raises it (at 90 it looks straight down);
// positive roll turns the picture counter-clockwise (at 90 the mesh's +x points up).
#pragma once

#include <Eigen/Core>

#include "ss/mesh/mesh.hpp"

namespace ss::render {

struct CameraOptions {
  int width = 800;         // image size in px, 1 to 8192
  int height = 800;
  double azimuth = 0;      // degrees about the world y axis, any finite value
  double elevation = 0;    // degrees above the horizontal, -90 to 90
  double fov = 30;         // perspective field of view across the smaller image side, degrees, 1 to 150
  bool ortho = false;      // orthographic instead of perspective (fov is then unused)
  double fill = 0.9;       // bounding sphere's image radius / half the smaller image side, (0, 1]
  double roll = 0;         // degrees the picture turns counter-clockwise about its centre (the camera
                           // about its view axis), any finite value

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

// A half-line in world space: origin + t * direction, t >= 0.
struct Ray {
  Eigen::Vector3d origin, direction;
};

// A camera placed for one mesh: matrices for OpenGL and the maths to project points.
struct Camera {
  int width = 0, height = 0;
  bool ortho = false;
  Eigen::Vector3d eye, target;        // world positions
  Eigen::Vector3d right, up, back;    // world directions of camera x, y, z (back = toward the viewer)
  double near = 0, far = 0;           // clip distances along the view axis
  double focal = 0;                   // perspective: pixels per unit of x/z; ortho: pixels per world unit
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();  // where the view axis meets the image, from its centre,
                                      // px (x right, y down): 0 when framed, a lens shift's offset otherwise
  Eigen::Matrix4f view, projection;   // OpenGL conventions (column vectors, clip space -1..1)

  // World point to camera space (x right, y up, z toward the viewer).
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const;
  // World direction (a normal) to camera space.
  Eigen::Vector3d direction_to_camera(const Eigen::Vector3d& world) const;
  // World point to pixel coordinates: x right, y down, pixel centres at integers.
  Eigen::Vector2d project(const Eigen::Vector3d& world) const;
  // Eye-space depth (distance along the view axis, as GBuffer::depth) of a world point.
  double depth(const Eigen::Vector3d& world) const { return (eye - world).dot(back); }
  // The ray that project() maps to pixel (x, y): from the eye (perspective) or from the eye's plane
  // (orthographic), with a direction scaled so that t is the depth of the point at t.
  Ray ray(double x, double y) const;
};

// Frames `bounds` as `options` say: the sphere's image is centred and its radius is
// fill * min(width, height) / 2 px (for perspective, the sphere's silhouette cone fits it).
Camera frame(const mesh::Sphere& bounds, const CameraOptions& options);

}  // namespace ss::render
