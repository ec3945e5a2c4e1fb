// The surface map from the renderer's triangle-index readback (private to the render module).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "ss/mesh/mesh.hpp"
#include "ss/render/surface.hpp"

namespace ss::render::detail {

// `triangle_pixels` as OpenGL reads it (rows bottom-up, -1 where nothing was drawn); `mask` the
// G-buffer's. Fills `surface` (its buffers reused when exclusive) with the triangle at each
// object pixel and the barycentric coordinates of the pixel centre's ray on it.
void fill_surface_map(const std::vector<int>& triangle_pixels, const cv::Mat& mask, const mesh::Mesh& mesh,
                      const Camera& camera, SurfaceMap& surface);

}  // namespace ss::render::detail
