// Analytic targets as G-buffers: orthographic ray casting along -z, one ray per pixel centre,
// exact normals from the analytic gradient at the hit point (not a mesh, no interpolation).
//
// Camera space as everywhere: x right, y up, z toward the viewer. Pixel (x, y) casts the ray
// X = x - cx, Y = cy - y (pixels are scene units). The object is built in its own frame, rotated by
// R = Rz * Ry * Rx (rotation = (rx, ry, rz) in degrees) and centred at (cx, cy).
#pragma once

#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/gbuffer.hpp"

namespace ss::procedural {

// sphere:    radius.
// ellipsoid: semi-axes `axes` (object x, y, z).
// torus:     ring of `radius` in the object xy plane (axis z, so unrotated it faces the viewer
//            with its hole visible), tube `minor_radius`.
// capsule:   a segment from -half_length to +half_length along object y, thickened by `radius`.
// blob:      a smooth union (polynomial smooth-min, `smoothness` px) of `spheres` (x, y, z, r),
//            positions relative to the centre in the object frame.
enum class Shape { Sphere, Ellipsoid, Torus, Capsule, Blob };

struct TargetOptions {
  Shape shape = Shape::Sphere;
  int width = 800;                       // image size, 1..8192
  int height = 800;
  double cx = -1, cy = -1;               // object centre in pixels; < 0 means the image centre (size-1)/2
  double radius = 250;                   // sphere / capsule radius, torus ring radius, px
  double minor_radius = 100;             // torus tube radius, px (< radius)
  cv::Vec3d axes{340, 220, 180};         // ellipsoid semi-axes, px
  double half_length = 120;              // capsule half segment length, px
  std::vector<cv::Vec4d> spheres{{-130, -60, 0, 170}, {150, -40, 20, 150}, {10, 150, -30, 130}};  // blob
  double smoothness = 60;                // blob smooth-min radius k, px (0 = hard union)
  cv::Vec3d rotation{0, 0, 0};           // degrees about object x, then y, then z
  int band = kDefaultBand;               // silhouette band computed on the result, 0..256

  // Throws std::invalid_argument naming the field, its value and what was expected.
  void check() const;
};

std::string_view to_string(Shape s);
Shape parse_shape(std::string_view s, std::string_view field = "shape");

// The target's G-buffer: unit normals, mask, depth (= D - z with D the bounding radius + 1),
// silhouette band. Throws std::invalid_argument when the object misses the image.
GBuffer analytic_target(const TargetOptions& o);

// The rotation matrix R = Rz * Ry * Rx of `rotation` (degrees), object frame to camera.
cv::Matx33d rotation_matrix(const cv::Vec3d& degrees);

}  // namespace ss::procedural
