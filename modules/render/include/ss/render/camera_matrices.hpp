// A camera given by its matrices, as another program hands it over (Blender, a game engine, a
// calibration): what analogy_render --camera-matrix and the Blender add-on render with.
//
// OpenGL's conventions throughout: column vectors, camera space x right, y up, looking down -z,
// clip space -1..1 on every axis, pixel centres at (i + 0.5) / size of the viewport. The view is a
// rigid world-to-camera transform (a rotation and a translation, no scale); the projection is a
// perspective or an orthographic one whose frustum may be off-centre (a lens shift), with square
// pixels and no skew. That covers every perspective and orthographic Blender camera at a pixel
// aspect of 1 (Object.calc_matrix_camera gives the projection).
#pragma once

#include <string>

#include <Eigen/Core>

#include "ss/render/camera.hpp"

namespace ss::render {

struct CameraMatrices {
  int width = 0, height = 0;  // image size, px, 1 to 8192
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        // world to camera
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  // camera to clip space
};

// The Camera the matrices describe: eye, axes, clip range, focal length and shift derived from them,
// and the matrices themselves (as float) for OpenGL, so a render with it is what OpenGL draws with
// them. Throws std::invalid_argument naming the size or matrix and what was wrong: a view that is not
// a rotation and a translation (a scaled or mirrored camera), a projection that is neither
// perspective nor orthographic, skewed, with non-square pixels, or whose clip range is not
// 0 < near < far.
Camera camera_from_matrices(const CameraMatrices& matrices);

// A camera's size and matrices (its float matrices, widened), e.g. of a framed camera.
CameraMatrices matrices_of(const Camera& camera);

// The file form, JSON: {"width": W, "height": H, "view": [[a, b, c, d], ...4 rows], "projection":
// [...4 rows]}, each matrix by rows as it is written on paper. Reading refuses (ss::InputError
// naming the file) a missing or unreadable file, bad JSON, other or missing keys, and matrices that
// are not 4 rows of 4 finite numbers; what camera_from_matrices refuses is its to say. Writing is
// atomic, with every double's shortest exact decimal, so a file read back gives the same bits.
CameraMatrices read_camera_matrices(const std::string& path);
void write_camera_matrices(const std::string& path, const CameraMatrices& matrices);

}  // namespace ss::render
