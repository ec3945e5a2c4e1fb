#include "ss/render/motion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "ray_triangle.hpp"
#include "ss/core/check.hpp"
#include "ss/core/gbuffer.hpp"

namespace ss::render {

namespace {

void check_map(const SurfaceMap& s, const char* name) {
  check_arg(!s.triangle.empty() && s.triangle.type() == CV_32SC1 && s.barycentric.type() == CV_32FC2 &&
                s.barycentric.size() == s.triangle.size() && s.camera.width == s.triangle.cols &&
                s.camera.height == s.triangle.rows,
            name, "not a rendered surface map", "a SurfaceMap from Renderer::render");
}

// Whether frame `to` sees the point `p` of triangle `tri`, which lands at `q` with depth `depth`.
class Visibility {
 public:
  Visibility(const SurfaceMap& to, const mesh::Mesh& to_mesh)
      : to_(to), mesh_(to_mesh), cam_(to.camera),
        depth_tolerance_(1e-5 * (to.camera.far - to.camera.near)),
        occluder_margin_(0.02 * (to.camera.far - to.camera.near)) {}

  bool sees(const Eigen::Vector3d& p, int tri, const Eigen::Vector2d& q, double depth) const {
    const int W = cam_.width, H = cam_.height;
    // Off-screen: outside the image's pixel areas or the clip range.
    if (!(q.x() >= -0.5 && q.x() < W - 0.5 && q.y() >= -0.5 && q.y() < H - 0.5)) return false;
    if (!(depth >= cam_.near && depth <= cam_.far)) return false;
    if (mesh_.report.closed && faces_away(p, tri)) return false;
    const int nx = std::min(int(std::floor(q.x() + 0.5)), W - 1), ny = std::min(int(std::floor(q.y() + 0.5)), H - 1);
    if (to_.triangle.at<int>(ny, nx) == tri) return true;  // its own triangle is drawn there
    // The depth test: any triangle drawn around the landing point that the ray meets in front.
    const Ray ray = cam_.ray(q.x(), q.y());
    int tested[9];
    int count = 0;
    for (int y = std::max(ny - 1, 0); y <= std::min(ny + 1, H - 1); ++y) {
      for (int x = std::max(nx - 1, 0); x <= std::min(nx + 1, W - 1); ++x) {
        const int other = to_.triangle.at<int>(y, x);
        if (other < 0 || other == tri || std::find(tested, tested + count, other) != tested + count) continue;
        tested[count++] = other;
        const detail::RayHit hit = detail::intersect(ray, mesh_, std::uint32_t(other));
        const double slack = 1e-7;
        if (hit.ok && hit.b1 >= -slack && hit.b2 >= -slack && hit.b1 + hit.b2 <= 1 + slack &&
            hit.t < depth - depth_tolerance_) {
          return false;
        }
      }
    }
    return !behind_dense_occluder(nx, ny, depth);
  }

 private:
  bool faces_away(const Eigen::Vector3d& p, int tri) const {
    const auto& t = mesh_.triangles[std::size_t(tri)];
    const Eigen::Vector3d p0 = mesh_.positions[t[0]].cast<double>();
    const Eigen::Vector3d normal = (mesh_.positions[t[1]].cast<double>() - p0).cross(mesh_.positions[t[2]].cast<double>() - p0);
    const Eigen::Vector3d view = cam_.ortho ? Eigen::Vector3d(-cam_.back) : Eigen::Vector3d(p - cam_.eye);
    return normal.dot(view) > 0;
  }

  // The pixel the point lands in shows a surface well in front of it. Near an occluder's edge
  // this errs towards disoccluded, which leaves a pixel out rather than matching it wrongly.
  bool behind_dense_occluder(int nx, int ny, double depth) const {
    return to_.triangle.at<int>(ny, nx) >= 0 && cam_.depth(surface_point(to_, mesh_, nx, ny)) < depth - occluder_margin_;
  }

  const SurfaceMap& to_;
  const mesh::Mesh& mesh_;
  const Camera& cam_;
  double depth_tolerance_, occluder_margin_;
};

}  // namespace

void compute_motion(const SurfaceMap& from, const mesh::Mesh& from_mesh, const SurfaceMap& to, const mesh::Mesh& to_mesh,
                    motion::MotionField& out) {
  check_map(from, "from");
  check_map(to, "to");
  if (&from_mesh != &to_mesh) {
    check_arg(to_mesh.positions.size() == from_mesh.positions.size() && to_mesh.triangles == from_mesh.triangles,
              "to_mesh",
              std::to_string(to_mesh.positions.size()) + " vertices, " + std::to_string(to_mesh.triangles.size()) +
                  " triangles",
              "the same triangles as from_mesh (" + std::to_string(from_mesh.triangles.size()) +
                  ") over as many vertices (" + std::to_string(from_mesh.positions.size()) + "), moved");
  }
  const int n = int(to_mesh.triangles.size());
  const auto fits = [n](const SurfaceMap& s) {
    double lo, hi;
    cv::minMaxLoc(s.triangle, &lo, &hi);
    return lo >= -1 && hi < n;
  };
  check_arg(fits(from) && fits(to), "surface map", "a triangle index beyond the mesh's", "a map rendered from this mesh");

  const int W = from.size().width, H = from.size().height;
  ensure_exclusive(out.motion, H, W, CV_32FC2);
  ensure_exclusive(out.disocclusion, H, W, CV_8UC1);
  const Visibility visibility(to, to_mesh);
  const Camera& cam = to.camera;
  for (int y = 0; y < H; ++y) {
    const int* tri = from.triangle.ptr<int>(y);
    const auto* bary = from.barycentric.ptr<cv::Vec2f>(y);
    auto* m = out.motion.ptr<cv::Vec2f>(y);
    auto* d = out.disocclusion.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; ++x) {
      if (tri[x] < 0) {  // the backdrop: hidden where the other frame's object covers it
        m[x] = {0, 0};
        const bool covered = x >= to.size().width || y >= to.size().height || to.triangle.at<int>(y, x) >= 0;
        d[x] = covered ? 255 : 0;
        continue;
      }
      const Eigen::Vector3d p = detail::point_on(to_mesh, std::uint32_t(tri[x]), bary[x][0], bary[x][1]);
      const double depth = cam.depth(p);
      if (!cam.ortho && !(depth > 0)) {  // behind the other camera: it has no image there
        m[x] = {0, 0};
        d[x] = 255;
        continue;
      }
      const Eigen::Vector2d q = cam.project(p);
      m[x] = {float(q.x() - x), float(q.y() - y)};
      d[x] = visibility.sees(p, tri[x], q, depth) ? 0 : 255;
    }
  }
}

motion::MotionField compute_motion(const SurfaceMap& from, const mesh::Mesh& from_mesh, const SurfaceMap& to,
                                   const mesh::Mesh& to_mesh) {
  motion::MotionField out;
  compute_motion(from, from_mesh, to, to_mesh, out);
  return out;
}

motion::MotionField motion_to_camera(Renderer& renderer, const SurfaceMap& from, const mesh::Mesh& mesh, const Camera& to) {
  SurfaceMap other;
  renderer.render(mesh, to, 0, other);
  return compute_motion(from, mesh, other, mesh);
}

NeighbourMotion motion_to_neighbours(Renderer& renderer, const SurfaceMap& here, const mesh::Mesh& mesh,
                                     const CameraOptions& camera, double azimuth_step, double elevation_step) {
  check_arg(std::isfinite(azimuth_step), "azimuth_step", azimuth_step, "a finite angle in degrees");
  check_arg(std::isfinite(elevation_step), "elevation_step", elevation_step, "a finite angle in degrees");
  const auto neighbour = [&](double sign) {
    CameraOptions o = camera;
    o.azimuth += sign * azimuth_step;
    o.elevation += sign * elevation_step;
    check_arg(o.elevation >= -90 && o.elevation <= 90,
              sign > 0 ? "the next frame's elevation" : "the previous frame's elevation", o.elevation,
              "degrees from -90 to 90 (elevation +- elevation_step)");
    return motion_to_camera(renderer, here, mesh, frame(mesh.bounding_sphere(), o));
  };
  NeighbourMotion n;
  n.previous = neighbour(-1);
  n.next = neighbour(+1);
  return n;
}

}  // namespace ss::render
