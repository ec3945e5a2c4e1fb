// Exact screen-space motion between two renders of one surface, from their surface maps.
//
// Each pixel's surface point (its triangle and barycentric coordinates, placed with the other
// frame's vertex positions) is projected by the other frame's camera. It is disoccluded (no match)
// when it lands off the other image or outside its clip range, faces away from the other camera
// on a closed mesh (whose back faces the renderer culls), or lies behind a triangle the other frame
// shows around the landing point (the depth test). Background pixels do not move: the backdrop
// stays on screen; they are disoccluded where the other frame shows the object over them.
//
// The depth test intersects the other camera's ray through the point with the triangles drawn at
// the 3x3 pixels around the landing point, exactly. An occluder made of triangles smaller than a
// pixel may have drawn none of the triangles that ray meets, so the point is also hidden when the
// pixel it lands in shows a surface nearer by more than 2% of the clip range. Within half a pixel
// of an occluding contour that rule calls some seen points hidden: it errs towards leaving a pixel
// out rather than matching it to the wrong surface.
#pragma once

#include "ss/mesh/mesh.hpp"
#include "ss/motion/motion.hpp"
#include "ss/render/renderer.hpp"
#include "ss/render/surface.hpp"

namespace ss::render {

// The motion of frame `from` to frame `to`. `from_mesh` and `to_mesh` are the meshes they were
// rendered from: one mesh seen by two cameras (pass it twice), or two frames of a mesh sequence
// (the same triangles, other positions; the cameras may differ as well). Writes into `out`,
// reusing its buffers when no other cv::Mat shares them. Throws std::invalid_argument when the two
// meshes' triangles differ or a surface map names a triangle its mesh does not have.
void compute_motion(const SurfaceMap& from, const mesh::Mesh& from_mesh, const SurfaceMap& to, const mesh::Mesh& to_mesh,
                    motion::MotionField& out);
motion::MotionField compute_motion(const SurfaceMap& from, const mesh::Mesh& from_mesh, const SurfaceMap& to,
                                   const mesh::Mesh& to_mesh);

// The motion of `from` (a render of `mesh`) to the view of the same mesh by `to`: renders that
// view's surface map with `renderer` for the depth test.
motion::MotionField motion_to_camera(Renderer& renderer, const SurfaceMap& from, const mesh::Mesh& mesh, const Camera& to);

// A view's motion to its neighbouring frames on a camera path that steps `azimuth_step` and
// `elevation_step` degrees a frame: the next frame is that far on, the previous as far back, each
// framing the mesh as `camera` says. `here` is the view of `camera` (its surface map). What
// render_gbuffer --azimuth-step and analogy_render --dump write, until the apps render sequences.
// Throws std::invalid_argument naming the elevation if a neighbour's leaves -90 to 90.
struct NeighbourMotion {
  motion::MotionField previous, next;
};
NeighbourMotion motion_to_neighbours(Renderer& renderer, const SurfaceMap& here, const mesh::Mesh& mesh,
                                     const CameraOptions& camera, double azimuth_step, double elevation_step);

}  // namespace ss::render
