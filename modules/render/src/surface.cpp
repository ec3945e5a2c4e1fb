#include "ss/render/surface.hpp"

#include <limits>
#include <string>

#include "ray_triangle.hpp"
#include "ss/core/check.hpp"
#include "ss/core/gbuffer.hpp"
#include "surface_fill.hpp"

namespace ss::render {

Eigen::Vector3d surface_point(const SurfaceMap& surface, const mesh::Mesh& mesh, int x, int y) {
  const int tri = surface.triangle.at<int>(y, x);
  if (tri < 0 || std::size_t(tri) >= mesh.triangles.size()) {
    throw std::invalid_argument("surface_point: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                ") shows triangle " + std::to_string(tri) + ", not one of the mesh's " +
                                std::to_string(mesh.triangles.size()));
  }
  const cv::Vec2f b = surface.barycentric.at<cv::Vec2f>(y, x);
  return detail::point_on(mesh, std::uint32_t(tri), b[0], b[1]);
}

cv::Mat surface_points(const SurfaceMap& surface, const mesh::Mesh& mesh) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat points(surface.size(), CV_32FC3, cv::Scalar::all(nan));
  for (int y = 0; y < points.rows; ++y) {
    const int* tri = surface.triangle.ptr<int>(y);
    auto* out = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < points.cols; ++x) {
      if (tri[x] < 0) continue;
      const Eigen::Vector3d p = surface_point(surface, mesh, x, y);
      out[x] = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
    }
  }
  return points;
}

namespace detail {

void fill_surface_map(const std::vector<int>& triangle_pixels, const cv::Mat& mask, const mesh::Mesh& mesh,
                      const Camera& camera, SurfaceMap& surface) {
  const int W = mask.cols, H = mask.rows;
  ensure_exclusive(surface.triangle, H, W, CV_32SC1);
  ensure_exclusive(surface.barycentric, H, W, CV_32FC2);
  surface.camera = camera;
  const int n = int(mesh.triangles.size());
  for (int y = 0; y < H; ++y) {
    const int* src = triangle_pixels.data() + std::size_t(H - 1 - y) * W;  // GL rows run bottom-up
    const auto* m = mask.ptr<std::uint8_t>(y);
    int* tri = surface.triangle.ptr<int>(y);
    auto* bary = surface.barycentric.ptr<cv::Vec2f>(y);
    for (int x = 0; x < W; ++x) {
      tri[x] = -1;
      bary[x] = {0, 0};
      if (!m[x]) continue;
      if (src[x] < 0 || src[x] >= n) {
        throw std::runtime_error("OpenGL: pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") drew triangle " +
                                 std::to_string(src[x]) + " of " + std::to_string(n));
      }
      tri[x] = src[x];
      // A triangle seen edge-on covers no pixel centre, so the ray meets its plane; the fallback
      // (its centroid) is for rounding at the most grazing angles.
      const RayHit hit = intersect(camera.ray(x, y), mesh, std::uint32_t(src[x]));
      bary[x] = hit.ok ? cv::Vec2f(float(hit.b1), float(hit.b2)) : cv::Vec2f(1 / 3.f, 1 / 3.f);
    }
  }
}

}  // namespace detail

}  // namespace ss::render
