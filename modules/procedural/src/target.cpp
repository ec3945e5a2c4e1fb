// Analytic targets by orthographic ray casting: closed-form intersections for the sphere and the
// ellipsoid, sphere tracing of exact (or 1-Lipschitz) signed distances for the torus, capsule and
// blob. Normals are the analytic gradient at the hit point, normalised.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ss/core/check.hpp"
#include "ss/procedural/target.hpp"

namespace ss::procedural {

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0; }

struct Sd {
  double d;
  cv::Vec3d grad;
};

Sd torus_sd(const cv::Vec3d& p, double R, double r) {
  const double q = std::hypot(p[0], p[1]);
  const double a = q - R;
  const double d = std::hypot(a, p[2]) - r;
  // Gradient: from the nearest point of the ring circle toward p.
  cv::Vec3d ring = q > 0 ? cv::Vec3d(p[0] / q * R, p[1] / q * R, 0) : cv::Vec3d(R, 0, 0);
  return {d, p - ring};
}

Sd capsule_sd(const cv::Vec3d& p, double h, double r) {
  const cv::Vec3d c(0, std::clamp(p[1], -h, h), 0);
  const cv::Vec3d v = p - c;
  return {cv::norm(v) - r, v};
}

Sd blob_sd(const cv::Vec3d& p, const std::vector<cv::Vec4d>& spheres, double k) {
  Sd acc{std::numeric_limits<double>::infinity(), {0, 0, 1}};
  for (const cv::Vec4d& s : spheres) {
    const cv::Vec3d v = p - cv::Vec3d(s[0], s[1], s[2]);
    const double len = cv::norm(v);
    const Sd b{len - s[3], len > 0 ? v / len : cv::Vec3d(0, 0, 1)};
    if (!std::isfinite(acc.d)) {
      acc = b;
      continue;
    }
    if (k <= 0) {
      if (b.d < acc.d) acc = b;
      continue;
    }
    // Polynomial smooth minimum; its gradient is exactly h * grad(a) + (1 - h) * grad(b), a convex
    // combination of unit vectors, so the result stays 1-Lipschitz (safe to sphere-trace).
    const double h = std::clamp(0.5 + 0.5 * (b.d - acc.d) / k, 0.0, 1.0);
    const double d = b.d * (1 - h) + acc.d * h - k * h * (1 - h);
    acc = {d, acc.grad * h + b.grad * (1 - h)};
  }
  return acc;
}

}  // namespace

void TargetOptions::check() const {
  check_arg(width >= 1 && width <= 8192, "width", width, "1 to 8192 px");
  check_arg(height >= 1 && height <= 8192, "height", height, "1 to 8192 px");
  check_arg(std::isfinite(cx) && std::isfinite(cy), "cx, cy", cv::Vec2d(cx, cy), "finite (< 0 for the image centre)");
  check_arg(band >= 0 && band <= 256, "band", band, "0 to 256 px");
  for (int i = 0; i < 3; ++i) check_arg(std::isfinite(rotation[i]), "rotation", rotation, "finite angles in degrees");
  switch (shape) {
    case Shape::Sphere:
      check_arg(positive(radius), "radius", radius, "a positive radius in px");
      break;
    case Shape::Ellipsoid:
      check_arg(positive(axes[0]) && positive(axes[1]) && positive(axes[2]), "axes", axes, "three positive semi-axes in px");
      break;
    case Shape::Torus:
      check_arg(positive(radius), "radius", radius, "a positive ring radius in px");
      check_arg(positive(minor_radius) && minor_radius < radius, "minor_radius", minor_radius,
                "a positive tube radius smaller than radius");
      break;
    case Shape::Capsule:
      check_arg(positive(radius), "radius", radius, "a positive radius in px");
      check_arg(std::isfinite(half_length) && half_length >= 0, "half_length", half_length, "0 or more px");
      break;
    case Shape::Blob:
      check_arg(!spheres.empty() && spheres.size() <= 64, "spheres", spheres.size(), "1 to 64 spheres");
      for (const cv::Vec4d& s : spheres) {
        check_arg(std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2]) && positive(s[3]),
                  "spheres", s, "finite (x, y, z) and a positive radius");
      }
      check_arg(std::isfinite(smoothness) && smoothness >= 0, "smoothness", smoothness, "0 or more px");
      break;
  }
}

std::string_view to_string(Shape s) {
  switch (s) {
    case Shape::Sphere: return "sphere";
    case Shape::Ellipsoid: return "ellipsoid";
    case Shape::Torus: return "torus";
    case Shape::Capsule: return "capsule";
    case Shape::Blob: return "blob";
  }
  return "?";
}

Shape parse_shape(std::string_view s, std::string_view field) {
  if (s == "sphere") return Shape::Sphere;
  if (s == "ellipsoid") return Shape::Ellipsoid;
  if (s == "torus") return Shape::Torus;
  if (s == "capsule") return Shape::Capsule;
  if (s == "blob") return Shape::Blob;
  fail_arg(field, to_display(s), "one of sphere, ellipsoid, torus, capsule, blob");
}

cv::Matx33d rotation_matrix(const cv::Vec3d& degrees) {
  const double k = std::numbers::pi / 180.0;
  const double a = degrees[0] * k, b = degrees[1] * k, c = degrees[2] * k;
  const cv::Matx33d rx(1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a));
  const cv::Matx33d ry(std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b));
  const cv::Matx33d rz(std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1);
  return rz * ry * rx;
}

GBuffer analytic_target(const TargetOptions& o) {
  o.check();
  const double cx = o.cx < 0 ? (o.width - 1) / 2.0 : o.cx;
  const double cy = o.cy < 0 ? (o.height - 1) / 2.0 : o.cy;
  const cv::Matx33d R = rotation_matrix(o.rotation);
  const cv::Matx33d Rt = R.t();

  double bound = 0;  // radius of a sphere about the centre that holds the object
  switch (o.shape) {
    case Shape::Sphere: bound = o.radius; break;
    case Shape::Ellipsoid: bound = std::max({o.axes[0], o.axes[1], o.axes[2]}); break;
    case Shape::Torus: bound = o.radius + o.minor_radius; break;
    case Shape::Capsule: bound = o.half_length + o.radius; break;
    case Shape::Blob:
      for (const cv::Vec4d& s : o.spheres) bound = std::max(bound, cv::norm(cv::Vec3d(s[0], s[1], s[2])) + s[3]);
      bound += o.smoothness;
      break;
  }
  const double D = bound + 1.0;  // the camera plane, z = D; depth = D - z
  const double eps = 1e-6 * std::max(1.0, bound);

  GBuffer gb;
  gb.mask = cv::Mat(o.height, o.width, CV_8UC1, cv::Scalar(0));
  gb.normals = cv::Mat(o.height, o.width, CV_32FC3, cv::Scalar(0, 0, 0));
  gb.depth = cv::Mat(o.height, o.width, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  const cv::Vec3d dir_obj = Rt * cv::Vec3d(0, 0, -1);

  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x) {
      const double X = x - cx, Y = cy - y;
      const double rr = X * X + Y * Y;
      if (rr > bound * bound) continue;
      bool hit = false;
      double t = 0;
      cv::Vec3d n;
      if (o.shape == Shape::Sphere) {
        const double z = std::sqrt(o.radius * o.radius - rr);
        t = D - z;
        n = cv::Vec3d(X, Y, z) / o.radius;
        hit = true;
      } else {
        const cv::Vec3d org = Rt * cv::Vec3d(X, Y, D);
        if (o.shape == Shape::Ellipsoid) {
          double A = 0, B = 0, C = -1;
          for (int i = 0; i < 3; ++i) {
            const double a2 = o.axes[i] * o.axes[i];
            A += dir_obj[i] * dir_obj[i] / a2;
            B += 2 * org[i] * dir_obj[i] / a2;
            C += org[i] * org[i] / a2;
          }
          const double disc = B * B - 4 * A * C;
          if (disc >= 0) {
            t = (-B - std::sqrt(disc)) / (2 * A);
            const cv::Vec3d p = org + dir_obj * t;
            n = R * cv::Vec3d(p[0] / (o.axes[0] * o.axes[0]), p[1] / (o.axes[1] * o.axes[1]), p[2] / (o.axes[2] * o.axes[2]));
            hit = true;
          }
        } else {
          const auto sd = [&](const cv::Vec3d& p) {
            if (o.shape == Shape::Torus) return torus_sd(p, o.radius, o.minor_radius);
            if (o.shape == Shape::Capsule) return capsule_sd(p, o.half_length, o.radius);
            return blob_sd(p, o.spheres, o.smoothness);
          };
          const double half = std::sqrt(std::max(0.0, bound * bound - rr));
          t = D - half;
          const double t1 = D + half;
          for (int it = 0; it < 20000 && t <= t1; ++it) {
            const Sd s = sd(org + dir_obj * t);
            if (s.d < eps) {
              n = R * s.grad;
              hit = cv::norm(n) > 0;
              break;
            }
            t += s.d;
          }
        }
      }
      if (!hit) continue;
      n /= cv::norm(n);
      gb.mask.at<std::uint8_t>(y, x) = 255;
      gb.normals.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
      gb.depth.at<float>(y, x) = static_cast<float>(t);
    }
  }
  check_arg(cv::countNonZero(gb.mask) > 0, "target", to_string(o.shape), "an object that covers at least one pixel centre of the image");
  compute_silhouette_band(gb, o.band);
  return gb;
}

}  // namespace ss::procedural
