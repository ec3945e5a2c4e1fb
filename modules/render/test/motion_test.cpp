// Exact motion against closed forms: a sphere and a cube on a turntable (orthographic and
// perspective), a mesh moved by a known translation, and the disocclusions of one cube passing
// behind another, against ray casts written plainly here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include <opencv2/imgproc.hpp>

#include "ss/mesh/generate.hpp"
#include "ss/render/motion.hpp"
#include "view_by_hand.hpp"

namespace ss::render {
namespace {

using testing::ViewByHand;

Renderer& shared_renderer() {
  static Renderer r;
  return r;
}

struct Rendered {
  GBuffer gbuffer;
  SurfaceMap surface;
};

Rendered render(const mesh::Mesh& m, const CameraOptions& o) {
  Rendered r;
  r.gbuffer = shared_renderer().render(m, frame(m.bounding_sphere(), o), 0, r.surface);
  r.gbuffer.depth = r.gbuffer.depth.clone();  // the next render reuses the renderer's buffers
  r.gbuffer.mask = r.gbuffer.mask.clone();
  return r;
}

// What a closed form says of one pixel of the first view: its point, or none.
using PointAt = std::function<std::optional<Eigen::Vector3d>(const ViewByHand&, int x, int y)>;
// Whether the second view sees a point (the closed form's visibility).
using Sees = std::function<bool(const ViewByHand&, const Eigen::Vector3d&)>;

struct Agreement {
  double worst = 0;           // px, over pixels the closed form and the field both call matched
  int matched = 0;            // such pixels
  int hidden_missed = 0;      // hidden by the closed form, matched by the field
  int visible_dropped = 0;    // seen by the closed form, disoccluded by the field
};

Agreement compare(const mesh::Mesh& m, const CameraOptions& a, const CameraOptions& b, const PointAt& point_at,
                  const Sees& sees) {
  const Rendered from = render(m, a), to = render(m, b);
  const motion::MotionField f = compute_motion(from.surface, m, to.surface, m);
  const ViewByHand va(m.bounding_sphere(), a), vb(m.bounding_sphere(), b);
  Agreement g;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (!from.gbuffer.mask.at<uchar>(y, x)) continue;
      const auto p = point_at(va, x, y);
      if (!p) continue;  // the mesh's silhouette pokes past the closed form's by a rounding
      const bool truth = sees(vb, *p), field = !f.disocclusion.at<uchar>(y, x);
      if (truth && field) {
        const cv::Vec2f mv = f.motion.at<cv::Vec2f>(y, x);
        const Eigen::Vector2d want = vb.project(*p) - Eigen::Vector2d(x, y);
        g.worst = std::max(g.worst, std::hypot(mv[0] - want.x(), mv[1] - want.y()));
        ++g.matched;
      }
      if (!truth && field) ++g.hidden_missed;
      if (truth && !field) ++g.visible_dropped;
    }
  }
  return g;
}

CameraOptions view(double azimuth, double elevation, bool ortho, int size = 320) {
  CameraOptions o;
  o.width = size;
  o.height = size - 40;
  o.azimuth = azimuth;
  o.elevation = elevation;
  o.ortho = ortho;
  return o;
}

TEST(Motion, SphereOnATurntableMatchesTheClosedForm) {
  const mesh::Mesh sphere = mesh::build(mesh::icosphere(6));
  const Eigen::Vector3d c = sphere.bounding_sphere().center.cast<double>();
  const double r = 1;  // the icosphere's vertices lie on the unit sphere; its faces are inside it
  const PointAt on_sphere = [&](const ViewByHand& v, int x, int y) -> std::optional<Eigen::Vector3d> {
    const auto [o, d] = v.ray(x, y);
    const auto t = testing::hit_sphere(o, d, c, r);
    if (!t) return std::nullopt;
    return o + *t * d;
  };
  // A point is seen where it faces the camera; a margin of 2 degrees keeps the limb, where the
  // tessellated silhouette and the true one part, out of the comparison of visibility.
  const double margin = std::sin(2 * M_PI / 180);
  for (const bool ortho : {true, false}) {
    for (const double step : {1.0, 4.0}) {
      SCOPED_TRACE(std::string(ortho ? "ortho" : "perspective") + ", step " + std::to_string(step));
      int limb = 0;
      const Sees facing = [&](const ViewByHand& v, const Eigen::Vector3d& p) {
        const Eigen::Vector3d to_eye = v.ortho ? v.back : Eigen::Vector3d((v.eye - p).normalized());
        const double cosine = (p - c).normalized().dot(to_eye);
        if (std::abs(cosine) < margin) ++limb;
        return cosine > 0;
      };
      const Agreement g = compare(sphere, view(30, 10, ortho), view(30 + step, 10, ortho), on_sphere, facing);
      std::printf("[ sphere %s step %.0f ] worst motion error %.4f px over %d pixels; near the limb %d\n",
                  ortho ? "ortho" : "persp", step, g.worst, g.matched, limb);
      EXPECT_GT(g.matched, 40000);
      EXPECT_LT(g.worst, 0.05);
      EXPECT_LE(g.hidden_missed + g.visible_dropped, limb);
    }
  }
}

TEST(Motion, CubeOnATurntableMatchesTheClosedForm) {
  const mesh::Mesh cube = mesh::build(mesh::box(Eigen::Vector3d(1, 0.7, 0.5)));
  const Eigen::Vector3d lo(-1, -0.7, -0.5), hi(1, 0.7, 0.5);
  const PointAt on_box = [&](const ViewByHand& v, int x, int y) -> std::optional<Eigen::Vector3d> {
    const auto [o, d] = v.ray(x, y);
    const auto t = testing::hit_box(o, d, lo, hi);
    if (!t) return std::nullopt;
    return o + *t * d;
  };
  // Seen when the other view's ray to the point enters the box there.
  const Sees first_hit = [&](const ViewByHand& v, const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = v.project(p);
    const auto [o, d] = v.ray(q.x(), q.y());
    const auto t = testing::hit_box(o, d, lo, hi);
    return t && (o + *t * d - p).norm() < 1e-6;
  };
  for (const bool ortho : {true, false}) {
    for (const double step : {1.0, 15.0}) {
      SCOPED_TRACE(std::string(ortho ? "ortho" : "perspective") + ", step " + std::to_string(step));
      const Agreement g = compare(cube, view(30, 20, ortho), view(30 + step, 20, ortho), on_box, first_hit);
      std::printf("[ cube %s step %.0f ] worst motion error %.2g px over %d pixels; %d + %d disagree on visibility\n",
                  ortho ? "ortho" : "persp", step, g.worst, g.matched, g.hidden_missed, g.visible_dropped);
      EXPECT_GT(g.matched, 20000);
      EXPECT_LT(g.worst, 0.05);
      // A step of 15 degrees from azimuth 30 turns no face away and hides no part of one: all seen.
      EXPECT_EQ(g.hidden_missed, 0);
      EXPECT_EQ(g.visible_dropped, 0);
    }
  }
}

TEST(Motion, AMeshSequenceMovesWithItsVertices) {
  // The same triangles with every vertex moved by t, seen by one camera: each visible point moves
  // by t's projection. The expected motion comes from the rasterised depth, not the surface map.
  const mesh::Mesh first = mesh::build(mesh::torus_knot());
  mesh::Mesh second = first;
  const Eigen::Vector3f t(0.12f, -0.07f, 0.f);
  for (auto& p : second.positions) p += t;
  for (const bool ortho : {true, false}) {
    SCOPED_TRACE(ortho ? "ortho" : "perspective");
    CameraOptions o = view(20, 15, ortho);
    const Camera cam = frame(first.bounding_sphere(), o);  // one camera for both frames
    SurfaceMap a, b;
    const GBuffer gb = shared_renderer().render(first, cam, 0, a);
    const cv::Mat depth = gb.depth.clone(), mask = gb.mask.clone();
    shared_renderer().render(second, cam, 0, b);
    const motion::MotionField f = compute_motion(a, first, b, second);
    double worst = 0;
    int matched = 0, dropped = 0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        if (!mask.at<uchar>(y, x)) continue;
        if (f.disocclusion.at<uchar>(y, x)) {
          ++dropped;
          continue;
        }
        const Ray ray = cam.ray(x, y);
        const Eigen::Vector3d p = ray.origin + double(depth.at<float>(y, x)) * ray.direction;
        const Eigen::Vector2d want = cam.project(p + t.cast<double>()) - Eigen::Vector2d(x, y);
        const cv::Vec2f m = f.motion.at<cv::Vec2f>(y, x);
        worst = std::max(worst, std::hypot(m[0] - want.x(), m[1] - want.y()));
        ++matched;
      }
    }
    std::printf("[ sequence %s ] worst motion error %.2g px over %d pixels, %d disoccluded\n", ortho ? "ortho" : "persp",
                worst, matched, dropped);
    EXPECT_LT(worst, 0.01);
    EXPECT_GT(matched, 15000);
    if (ortho) {
      // Orthographic: parallel rays see the same points after a translation, and every one moves
      // by the same number of px. Only a point that lands within half a pixel of an occluding
      // contour of the knot over itself may be called hidden (the depth test errs that way).
      EXPECT_LT(dropped, matched / 500);
      for (int y = 1; y + 1 < mask.rows; ++y) {
        for (int x = 1; x + 1 < mask.cols; ++x) {
          if (!mask.at<uchar>(y, x) || !f.disocclusion.at<uchar>(y, x)) continue;
          double lo = 1e30, hi = 0;
          for (int v = y - 1; v <= y + 1; ++v)
            for (int u = x - 1; u <= x + 1; ++u) {
              lo = std::min(lo, double(depth.at<float>(v, u)));
              hi = std::max(hi, double(depth.at<float>(v, u)));
            }
          EXPECT_GT(hi - lo, 0.02 * (cam.far - cam.near)) << "disoccluded away from a contour at " << x << "," << y;
        }
      }
      const Eigen::Vector2d want = cam.project(t.cast<double>()) - cam.project(Eigen::Vector3d::Zero());
      cv::Mat moved;
      cv::absdiff(f.motion, cv::Scalar(want.x(), want.y()), moved);
      moved.setTo(0, mask == 0);
      EXPECT_LT(cv::norm(moved, cv::NORM_INF), 1e-3);
    } else {
      EXPECT_LT(dropped, matched / 200);  // seen from a little aside, the knot hides a sliver of itself
    }
  }
  mesh::Mesh other = mesh::build(mesh::icosphere(2));
  SurfaceMap a, b;
  shared_renderer().render(first, frame(first.bounding_sphere(), CameraOptions{}), 0, a);
  shared_renderer().render(other, frame(other.bounding_sphere(), CameraOptions{}), 0, b);
  EXPECT_THROW(compute_motion(a, first, b, other), std::invalid_argument);  // other triangles
}

// The nearest hit along a ray in a scene cast by hand, and which part it is (1, 2, ...; 0 none).
using Cast = std::function<std::optional<Eigen::Vector3d>(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int& which)>;

struct Revealed {
  int truth = 0, field = 0;  // object pixels of the second frame the first does not see
  int wrong = 0;             // pixels (object or backdrop) where the mask and the cast disagree, away from edges
};

// The second frame's disocclusion mask towards the first, against the scene cast by hand.
Revealed compare_revealed(const mesh::Mesh& m, const Cast& cast, const CameraOptions& first, const CameraOptions& second) {
  const Rendered t0 = render(m, first), t1 = render(m, second);
  const motion::MotionField f = compute_motion(t1.surface, m, t0.surface, m);
  const ViewByHand v0(m.bounding_sphere(), first), v1(m.bounding_sphere(), second);
  cv::Mat truth(f.size(), CV_8UC1, cv::Scalar(0)), part(f.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < truth.rows; ++y) {
    for (int x = 0; x < truth.cols; ++x) {
      const auto [o1, d1] = v1.ray(x, y);
      int which = 0, ignored = 0;
      const auto p = cast(o1, d1, which);
      part.at<uchar>(y, x) = uchar(which);
      if (!p) {  // the backdrop, hidden where the first frame shows the object
        const auto [o0, d0] = v0.ray(x, y);
        truth.at<uchar>(y, x) = cast(o0, d0, ignored) ? 255 : 0;
        continue;
      }
      const Eigen::Vector2d q = v0.project(*p);
      const auto [o0, d0] = v0.ray(q.x(), q.y());
      const auto seen = cast(o0, d0, ignored);
      const bool on_screen = q.x() >= -0.5 && q.x() < first.width - 0.5 && q.y() >= -0.5 && q.y() < first.height - 0.5;
      truth.at<uchar>(y, x) = on_screen && seen && (*seen - *p).norm() < 1e-6 ? 0 : 255;
    }
  }
  // Only a pixel next to a change of the cast's answer, or of the part it sees, may differ: the
  // rasteriser and the cast can split a pixel on an edge either way.
  const auto changes = [](const cv::Mat& labels) {
    cv::Mat grown, shrunk;
    cv::dilate(labels, grown, cv::Mat());
    cv::erode(labels, shrunk, cv::Mat());
    return cv::Mat(grown != shrunk);
  };
  const cv::Mat near_edge = changes(truth) | changes(part);
  cv::Mat object_truth = truth.clone(), object_field = f.disocclusion.clone();
  object_truth.setTo(0, t1.gbuffer.mask == 0);
  object_field.setTo(0, t1.gbuffer.mask == 0);
  return {cv::countNonZero(object_truth), cv::countNonZero(object_field),
          cv::countNonZero((f.disocclusion != truth) & ~near_edge)};
}

// Two separated cubes; from azimuth 64 the nearer (+x) one hides part of the other, from 52 none.
TEST(Motion, DisocclusionsWhereOneCubePassesBehindAnother) {
  const double h = 0.5, gap = 1.2;
  mesh::PolygonSoup soup = mesh::box(Eigen::Vector3d::Constant(h));
  soup.append(mesh::box(Eigen::Vector3d::Constant(h)), Eigen::Vector3f(float(2 * gap), 0, 0));
  const mesh::Mesh m = mesh::build(soup);  // cubes centred at x = 0 and x = 2 gap
  const Eigen::Vector3d boxes[2][2] = {{Eigen::Vector3d::Constant(-h), Eigen::Vector3d::Constant(h)},
                                       {Eigen::Vector3d(2 * gap - h, -h, -h), Eigen::Vector3d(2 * gap + h, h, h)}};
  const Cast cast = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, int& which) -> std::optional<Eigen::Vector3d> {
    std::optional<double> best;
    for (int k = 0; k < 2; ++k) {
      const auto t = testing::hit_box(o, d, boxes[k][0], boxes[k][1]);
      if (t && (!best || *t < *best)) {
        best = t;
        which = k + 1;
      }
    }
    if (!best) return std::nullopt;
    return o + *best * d;
  };
  for (const bool ortho : {true, false}) {
    SCOPED_TRACE(ortho ? "ortho" : "perspective");
    const Revealed r = compare_revealed(m, cast, view(64, 10, ortho, 360), view(52, 10, ortho, 360));
    std::printf("[ two cubes %s ] revealed object pixels: cast %d, field %d; wrong away from edges %d\n",
                ortho ? "ortho" : "persp", r.truth, r.field, r.wrong);
    EXPECT_GT(r.truth, 800);
    EXPECT_EQ(r.wrong, 0);
    EXPECT_NEAR(r.field, r.truth, 0.05 * r.truth);
  }
}

// A sphere of triangles far smaller than a pixel passes in front of a box: most of its triangles
// cover no pixel centre, so the depth test falls back on the depth of the pixels around.
TEST(Motion, DisocclusionsBehindAnOccluderOfSubPixelTriangles) {
  mesh::PolygonSoup soup = mesh::icosphere(6, 0.5);
  const Eigen::Vector3d lo(-1.2, -0.8, -1.7), hi(1.2, 0.8, -1.3);
  soup.append(mesh::box((hi - lo) / 2), ((hi + lo) / 2).cast<float>());
  const mesh::Mesh m = mesh::build(soup);
  const Cast cast = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, int& which) -> std::optional<Eigen::Vector3d> {
    const auto s = testing::hit_sphere(o, d.normalized(), Eigen::Vector3d::Zero(), 0.5);
    const auto b = testing::hit_box(o, d, lo, hi);
    if (s && (!b || *s / d.norm() < *b)) {
      which = 1;
      return o + *s * d.normalized();
    }
    if (!b) return std::nullopt;
    which = 2;
    return o + *b * d;
  };
  for (const bool ortho : {true, false}) {
    SCOPED_TRACE(ortho ? "ortho" : "perspective");
    const Revealed r = compare_revealed(m, cast, view(0, 5, ortho, 200), view(10, 5, ortho, 200));
    std::printf("[ dense sphere %s ] revealed object pixels: cast %d, field %d; wrong away from edges %d\n",
                ortho ? "ortho" : "persp", r.truth, r.field, r.wrong);
    EXPECT_GT(r.truth, 200);
    EXPECT_EQ(r.wrong, 0);
    EXPECT_NEAR(r.field, r.truth, 0.1 * r.truth);
  }
}

// Shading fixed to the surface (a light fixed in the world) moves with it: the next frame warped back
// along the exact motion gives this frame's shading wherever the mask keeps a pixel.
TEST(Motion, WarpingTheNextFrameBackGivesThisFrame) {
  const mesh::Mesh m = mesh::build(mesh::torus_knot());
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.8, 0.5).normalized();
  const auto shade = [&](const Rendered& r) {
    const Camera& cam = r.surface.camera;
    cv::Mat image(r.gbuffer.size(), CV_32FC1, cv::Scalar(0));
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) {
        const cv::Vec3f n = r.gbuffer.normals.at<cv::Vec3f>(y, x);
        const Eigen::Vector3d world = n[0] * cam.right + n[1] * cam.up + n[2] * cam.back;
        image.at<float>(y, x) = float(std::max(0.0, world.dot(light)));
      }
    return image;
  };
  for (const bool ortho : {true, false}) {
    SCOPED_TRACE(ortho ? "ortho" : "perspective");
    Rendered now = render(m, view(20, 10, ortho)), next = render(m, view(23, 10, ortho));
    now.gbuffer.normals = now.gbuffer.normals.clone();
    const cv::Mat a = shade(now), b = shade(next);
    const motion::MotionField f = compute_motion(now.surface, m, next.surface, m);
    const motion::Warped w = motion::warp(b, f);
    const cv::Mat object = (now.gbuffer.mask != 0) & (w.valid != 0);
    cv::Mat diff, unwarped;
    cv::absdiff(w.image, a, diff);
    cv::absdiff(b, a, unwarped);
    const double warped_error = cv::mean(diff, object)[0], plain_error = cv::mean(unwarped, object)[0];
    std::printf("[ warp %s ] mean |shading difference|: warped back %.4f, not warped %.4f, %d pixels kept\n",
                ortho ? "ortho" : "persp", warped_error, plain_error, cv::countNonZero(object));
    EXPECT_GT(cv::countNonZero(object), 0.95 * cv::countNonZero(now.gbuffer.mask));
    EXPECT_LT(warped_error, 0.01);
    EXPECT_GT(plain_error, 5 * warped_error);
  }
}

}  // namespace
}  // namespace ss::render
