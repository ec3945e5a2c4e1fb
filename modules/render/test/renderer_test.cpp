// Rendering through OSMesa, checked against geometry worked out by hand. These tests need no
// display and no GPU (Mesa's llvmpipe), so they run everywhere, CI included; none is skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "ss/mesh/generate.hpp"
#include "ss/render/renderer.hpp"

namespace ss::render {
namespace {

Renderer& shared_renderer() {
  static Renderer r;
  return r;
}

double angle_deg(const cv::Vec3f& a, const Eigen::Vector3d& b) {
  const double c = std::clamp(double(a[0]) * b.x() + double(a[1]) * b.y() + double(a[2]) * b.z(), -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

// The camera of camera.hpp, derived again here from its description.
struct Expected {
  Eigen::Vector3d back, right, up;
};
Expected axes(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * M_PI / 180, e = elevation_deg * M_PI / 180;
  Expected x;
  x.back = {std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)};  // toward the camera
  x.right = {std::cos(a), 0, -std::sin(a)};
  x.up = x.back.cross(x.right);
  return x;
}

struct SphereResult {
  double mean_error_deg = 0;
  double area_ratio = 0;  // mask pixels / (pi r^2)
};

// Renders a unit sphere mesh orthographically at size w; compares with the analytic sphere.
SphereResult check_sphere(const mesh::Mesh& m, int w) {
  CameraOptions o;
  o.width = o.height = w;
  o.ortho = true;
  const GBuffer gb = shared_renderer().render(m, o);
  EXPECT_NO_THROW(gb.check());
  const double r = o.fill * w / 2.0, c = (w - 1) / 2.0;
  double sum = 0;
  int n = 0;
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!gb.mask.at<uchar>(y, x)) continue;
      const double nx = (x - c) / r, ny = -(y - c) / r, rr = nx * nx + ny * ny;
      if (rr > 1) continue;  // the mesh's silhouette may poke out by a rounding
      sum += angle_deg(gb.normals.at<cv::Vec3f>(y, x), Eigen::Vector3d(nx, ny, std::sqrt(1 - rr)));
      ++n;
    }
  }
  return {sum / n, cv::countNonZero(gb.mask) / (M_PI * r * r)};
}

TEST(Renderer, IcosphereMatchesTheAnalyticSphere) {
  const SphereResult s = check_sphere(mesh::build(mesh::icosphere(5)), 400);
  EXPECT_LT(s.mean_error_deg, 1.0);
  EXPECT_NEAR(s.area_ratio, 1.0, 0.01);
}

TEST(Renderer, UvSphereMatchesTheAnalyticSphere) {
  const SphereResult s = check_sphere(mesh::build(mesh::uv_sphere(90, 180)), 400);
  EXPECT_LT(s.mean_error_deg, 1.0);
  EXPECT_NEAR(s.area_ratio, 1.0, 0.01);
}

TEST(Renderer, PerspectiveSphereFillsTheFramedDisc) {
  // The camera puts the sphere's silhouette cone at fill * half the smaller side.
  CameraOptions o;
  o.width = 320;
  o.height = 240;
  o.fov = 40;
  const GBuffer gb = shared_renderer().render(mesh::build(mesh::icosphere(5)), o);
  const double r = o.fill * 240 / 2.0;
  EXPECT_NEAR(cv::countNonZero(gb.mask) / (M_PI * r * r), 1.0, 0.01);
  // The centre pixel looks straight at the sphere: normal toward the viewer, depth d - 1.
  const double d = 1.0 / std::sin(std::atan(o.fill * std::tan(20 * M_PI / 180)));
  const cv::Vec3f n = gb.normals.at<cv::Vec3f>(119, 159);  // next to the centre (159.5, 119.5)
  EXPECT_GT(n[2], 0.999f);
  EXPECT_NEAR(gb.depth.at<float>(119, 159), d - 1, 1e-2);
  EXPECT_TRUE(std::isinf(gb.depth.at<float>(0, 0)));
}

TEST(Renderer, RotatedCamerasMoveMarkersWhereTheMathsSays) {
  const std::vector<Eigen::Vector3d> markers = {{1, 0, 0}, {-1, 0.1, 0.3}, {0.2, 0.8, -0.5}, {0, -0.6, 0.9}};
  mesh::PolygonSoup scene;
  for (const auto& p : markers) scene.append(mesh::icosphere(3, 0.06), p.cast<float>());
  const mesh::Mesh m = mesh::build(scene);
  const mesh::Sphere bounds = m.bounding_sphere();
  const Eigen::Vector3d c = bounds.center.cast<double>();
  struct View { double az, el; bool ortho; };
  for (const View v : {View{0, 0, true}, {35, 0, true}, {90, 0, true}, {200, 25, true}, {-60, -40, true},
                       {0, 90, true}, {30, 20, false}, {135, -30, false}}) {
    SCOPED_TRACE("azimuth " + std::to_string(v.az) + " elevation " + std::to_string(v.el) + (v.ortho ? " ortho" : " perspective"));
    CameraOptions o;
    o.width = 400;
    o.height = 300;
    o.azimuth = v.az;
    o.elevation = v.el;
    o.ortho = v.ortho;
    const GBuffer gb = shared_renderer().render(m, o);
    const Expected ax = axes(v.az, v.el);
    const double half = 150, R = bounds.radius;
    std::vector<Eigen::Vector2d> expected;
    for (const auto& p : markers) {
      const Eigen::Vector3d q = p - c;
      double sx, sy;
      if (v.ortho) {
        const double s = o.fill * half / R;
        sx = s * q.dot(ax.right);
        sy = s * q.dot(ax.up);
      } else {
        const double t = o.fill * std::tan(o.fov / 2 * M_PI / 180), d = R / std::sin(std::atan(t));
        const Eigen::Vector3d e = q - d * ax.back;  // from the eye
        const double f = half / std::tan(o.fov / 2 * M_PI / 180);
        sx = f * e.dot(ax.right) / -e.dot(ax.back);
        sy = f * e.dot(ax.up) / -e.dot(ax.back);
      }
      expected.push_back({199.5 + sx, 149.5 - sy});
    }
    // Each connected blob of the mask is one marker (or two, overlapping: then skip the view's check
    // for those). Its centroid is the marker's centre.
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(gb.mask, labels, stats, centroids, 8);
    int matched = 0;
    for (const auto& e : expected) {
      double best = 1e9;
      for (int k = 1; k < n; ++k) best = std::min(best, std::hypot(centroids.at<double>(k, 0) - e.x(), centroids.at<double>(k, 1) - e.y()));
      if (n - 1 == int(markers.size())) {
        EXPECT_LT(best, v.ortho ? 0.3 : 1.0) << "marker expected at " << e.transpose();
        ++matched;
      }
    }
    EXPECT_EQ(n - 1, int(markers.size())) << "markers overlap in this view; choose another";
    EXPECT_EQ(matched, int(markers.size()));
  }
}

TEST(Renderer, HandWorkedViews) {
  // One marker on +z, one big sphere at the origin for scale. From azimuth 90 (the camera on +x,
  // looking toward -x) +z is on the left; from elevation 90 (looking down, image up = -z) it is
  // at the bottom.
  mesh::PolygonSoup scene = mesh::icosphere(3, 0.5);
  scene.append(mesh::icosphere(2, 0.1), Eigen::Vector3f(0, 0, 1.4f));
  const mesh::Mesh m = mesh::build(scene);
  auto marker_centroid = [&](double az, double el) {
    CameraOptions o;
    o.width = o.height = 200;
    o.ortho = true;
    o.azimuth = az;
    o.elevation = el;
    const GBuffer gb = shared_renderer().render(m, o);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(gb.mask, labels, stats, centroids, 8);
    EXPECT_EQ(n, 3);
    int small = stats.at<int>(1, cv::CC_STAT_AREA) < stats.at<int>(2, cv::CC_STAT_AREA) ? 1 : 2;
    return cv::Point2d(centroids.at<double>(small, 0), centroids.at<double>(small, 1));
  };
  const cv::Point2d side = marker_centroid(90, 0), top = marker_centroid(0, 90);
  EXPECT_LT(side.x, 60);
  EXPECT_GT(top.y, 140);
  EXPECT_NEAR(top.x, 99.5, 0.5);
}

TEST(Renderer, CubeFacesHaveConstantNormals) {
  for (int variant = 0; variant < 2; ++variant) {
    mesh::LoadOptions lo;
    if (variant == 0) lo.normals = mesh::NormalMode::Face;
    else lo.crease_angle_deg = 45;  // shared corners, split at the 90-degree edges
    const mesh::Mesh cube = mesh::build(mesh::box(), lo);
    CameraOptions o;
    o.width = o.height = 300;
    o.azimuth = 30;
    o.elevation = 20;
    const GBuffer gb = shared_renderer().render(cube, o);
    const Expected ax = axes(30, 20);
    const Eigen::Vector3d faces[3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};  // the three facing the camera
    int count[3] = {0, 0, 0};
    int total = 0;
    for (int y = 0; y < 300; ++y) {
      for (int x = 0; x < 300; ++x) {
        if (!gb.mask.at<uchar>(y, x)) continue;
        ++total;
        const cv::Vec3f n = gb.normals.at<cv::Vec3f>(y, x);
        int which = -1;
        for (int f = 0; f < 3; ++f) {
          const Eigen::Vector3d want(faces[f].dot(ax.right), faces[f].dot(ax.up), faces[f].dot(ax.back));
          if ((Eigen::Vector3d(n[0], n[1], n[2]) - want).norm() < 1e-4) which = f;
        }
        ASSERT_GE(which, 0) << "pixel " << x << "," << y << " normal " << n;
        ++count[which];
      }
    }
    for (int f = 0; f < 3; ++f) EXPECT_GT(count[f], total / 10) << "face " << f;
  }
}

TEST(Renderer, MaskNormalsDepthAndBandAgree) {
  const mesh::Mesh m = mesh::build(mesh::torus_knot());
  CameraOptions o;
  o.width = 240;
  o.height = 200;
  o.azimuth = 20;
  o.elevation = 10;
  const GBuffer gb = shared_renderer().render(m, o, 7);
  ASSERT_NO_THROW(gb.check());
  EXPECT_EQ(gb.band, 7);
  for (int y = 0; y < gb.mask.rows; ++y) {
    for (int x = 0; x < gb.mask.cols; ++x) {
      const bool in = gb.mask.at<uchar>(y, x) != 0;
      const cv::Vec3f n = gb.normals.at<cv::Vec3f>(y, x);
      const float d = gb.depth.at<float>(y, x);
      if (in) {
        ASSERT_NEAR(cv::norm(n), 1.0, 1e-5);
        ASSERT_TRUE(std::isfinite(d) && d > 0);
      } else {
        ASSERT_EQ(cv::norm(n), 0.0);
        ASSERT_TRUE(std::isinf(d));
        if (gb.in_band(x, y)) {
          const cv::Vec2i s = gb.nearest.at<cv::Vec2i>(y, x);
          ASSERT_TRUE(gb.mask.at<uchar>(s[1], s[0]));
          ASSERT_LE(gb.band_distance.at<float>(y, x), 7.0f + 1e-4f);
        }
      }
    }
  }
}

TEST(Renderer, NearerSurfacesHideFartherOnes) {
  // Two spheres on the view axis: only the front one shows, at its own depth.
  mesh::PolygonSoup scene = mesh::icosphere(3, 0.5);
  scene.append(mesh::icosphere(3, 0.5), Eigen::Vector3f(0, 0, -2));
  CameraOptions o;
  o.width = o.height = 200;
  o.ortho = true;
  const GBuffer gb = shared_renderer().render(mesh::build(scene), o);
  // Bounding sphere: centre (0, 0, -1), radius 1.5; ortho camera 3 radii away, on +z.
  EXPECT_NEAR(gb.depth.at<float>(99, 99), (3 * 1.5 - 1.0) - 0.5, 1e-2);
  const double r = 0.9 * 100 * 0.5 / 1.5;
  EXPECT_NEAR(cv::countNonZero(gb.mask) / (M_PI * r * r), 1.0, 0.03);
}

TEST(Renderer, OpenSurfacesShowTheirInsideTowardTheViewer) {
  mesh::PolygonSoup quad;
  quad.points = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.add_face({0, 1, 2, 3});  // faces +z
  const mesh::Mesh m = mesh::build(quad);
  EXPECT_FALSE(m.report.closed);
  for (double az : {0.0, 180.0}) {
    CameraOptions o;
    o.width = o.height = 64;
    o.azimuth = az;
    const GBuffer gb = shared_renderer().render(m, o);
    EXPECT_GT(cv::countNonZero(gb.mask), 1000);
    EXPECT_NEAR(gb.normals.at<cv::Vec3f>(32, 32)[2], 1.0, 1e-5) << "azimuth " << az;
  }
}

TEST(Renderer, IsReusableAcrossSizesAndKeepsEarlierResultsIntact) {
  const mesh::Mesh m = mesh::build(mesh::torus_knot());
  CameraOptions a, b;
  a.width = 120;
  a.height = 90;
  b.width = 200;
  b.height = 260;
  b.azimuth = 45;
  Renderer r;
  const GBuffer first = r.render(m, a);
  const cv::Mat first_normals = first.normals.clone(), first_mask = first.mask.clone();
  const GBuffer second = r.render(m, b);
  const GBuffer third = r.render(m, a);  // `first` is still held: its buffers must not be reused
  EXPECT_EQ(second.size(), cv::Size(200, 260));
  EXPECT_EQ(cv::norm(first.normals, first_normals, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(first.mask, first_mask, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(third.normals, first.normals, cv::NORM_INF), 0);
  // A fresh renderer gives the same bytes.
  Renderer fresh;
  EXPECT_EQ(cv::norm(fresh.render(m, b).normals, second.normals, cv::NORM_INF), 0);
  EXPECT_NE(r.description().find("4.5"), std::string::npos) << r.description();
  // Moving keeps the context.
  Renderer moved = std::move(fresh);
  EXPECT_EQ(cv::norm(moved.render(m, a).mask, first.mask, cv::NORM_INF), 0);
}

TEST(Renderer, RefusesBadInputs) {
  mesh::Mesh m = mesh::build(mesh::icosphere(1));
  Renderer& r = shared_renderer();
  EXPECT_THROW(r.render(m, CameraOptions{}, -1), std::invalid_argument);
  EXPECT_THROW(r.render(m, CameraOptions{}, 300), std::invalid_argument);
  CameraOptions o;
  o.width = 0;
  EXPECT_THROW(r.render(m, o), std::invalid_argument);
  m.normals.pop_back();
  EXPECT_THROW(r.render(m, CameraOptions{}), std::invalid_argument);
  EXPECT_THROW(r.render(mesh::Mesh{}, CameraOptions{}), std::invalid_argument);
  // An index past the arrays is refused before OpenGL would read there, with either camera.
  mesh::Mesh bad = mesh::build(mesh::icosphere(1));
  const Camera cam = frame(bad.bounding_sphere(), CameraOptions{});
  bad.triangles[3][1] = 100000;
  EXPECT_THROW(r.render(bad, cam), std::invalid_argument);
  EXPECT_THROW(r.render(bad, CameraOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace ss::render
