#include "ss/mesh/generate.hpp"

#include <cmath>
#include <map>
#include <numeric>

#include <Eigen/Geometry>

#include "ss/core/check.hpp"

namespace ss::mesh {

namespace {

// Adds triangle (a, b, c), flipped if needed so that its normal points away from `inside`.
void add_outward(PolygonSoup& s, std::int64_t a, std::int64_t b, std::int64_t c, const Eigen::Vector3d& inside) {
  const Eigen::Vector3d pa = s.points[a].cast<double>(), pb = s.points[b].cast<double>(), pc = s.points[c].cast<double>();
  const Eigen::Vector3d n = (pb - pa).cross(pc - pa);
  if (n.dot((pa + pb + pc) / 3.0 - inside) >= 0) s.add_triangle(a, b, c);
  else s.add_triangle(a, c, b);
}

}  // namespace

PolygonSoup icosphere(int subdivisions, double radius) {
  check_arg(subdivisions >= 0 && subdivisions <= 9, "subdivisions", subdivisions, "0 to 9");
  check_arg(std::isfinite(radius) && radius > 0, "radius", radius, "a positive length");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = int(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f.swap(next);
  }
  PolygonSoup s;
  s.points.reserve(v.size());
  for (const auto& p : v) s.points.push_back((p * radius).cast<float>());
  for (const auto& tri : f) add_outward(s, tri[0], tri[1], tri[2], Eigen::Vector3d::Zero());
  return s;
}

PolygonSoup uv_sphere(int stacks, int slices, double radius) {
  check_arg(stacks >= 2 && stacks <= 100000, "stacks", stacks, "2 to 100000");
  check_arg(slices >= 3 && slices <= 100000, "slices", slices, "3 to 100000");
  check_arg(std::isfinite(radius) && radius > 0, "radius", radius, "a positive length");
  PolygonSoup s;
  s.points.push_back(Eigen::Vector3f(0, float(radius), 0));
  for (int i = 1; i < stacks; ++i) {
    const double th = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double ph = 2 * M_PI * j / slices;
      s.points.push_back((radius * Eigen::Vector3d(std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph))).cast<float>());
    }
  }
  s.points.push_back(Eigen::Vector3f(0, float(-radius), 0));
  const auto ring = [slices](int i, int j) { return std::int64_t(1 + (i - 1) * slices + (j % slices)); };
  const std::int64_t south = std::int64_t(s.points.size()) - 1;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (int j = 0; j < slices; ++j) add_outward(s, 0, ring(1, j), ring(1, j + 1), o);
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      add_outward(s, ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), o);
      add_outward(s, ring(i, j), ring(i + 1, j + 1), ring(i, j + 1), o);
    }
  }
  for (int j = 0; j < slices; ++j) add_outward(s, south, ring(stacks - 1, j + 1), ring(stacks - 1, j), o);
  return s;
}

PolygonSoup box(const Eigen::Vector3d& h) {
  check_arg(h.allFinite() && (h.array() > 0).all(), "half_extent", h.transpose(), "positive lengths");
  PolygonSoup s;
  const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (const auto& c : corner) {
    s.points.push_back(Eigen::Vector3d((2 * c[0] - 1) * h.x(), (2 * c[1] - 1) * h.y(), (2 * c[2] - 1) * h.z()).cast<float>());
  }
  s.add_face({0, 3, 2, 1});  // -z
  s.add_face({4, 5, 6, 7});  // +z
  s.add_face({0, 1, 5, 4});  // -y
  s.add_face({2, 3, 7, 6});  // +y
  s.add_face({1, 2, 6, 5});  // +x
  s.add_face({0, 4, 7, 3});  // -x
  return s;
}

void TorusKnotOptions::check() const {
  check_arg(p >= 1 && p <= 64, "p", p, "1 to 64");
  check_arg(q >= 1 && q <= 64, "q", q, "1 to 64");
  check_arg(std::gcd(p, q) == 1, "q", q, "coprime with p = " + std::to_string(p) + " (else the curve repeats itself)");
  check_arg(segments >= 8 && segments <= 1 << 20, "segments", segments, "8 to 2^20");
  check_arg(sides >= 3 && sides <= 4096, "sides", sides, "3 to 4096");
  check_arg(std::isfinite(major) && major > 0, "major", major, "a positive radius");
  check_arg(std::isfinite(minor) && minor > 0 && minor < major, "minor", minor, "a positive radius below major");
  check_arg(std::isfinite(tube) && tube > 0 && tube < minor, "tube", tube, "a positive radius below minor");
}

PolygonSoup torus_knot(const TorusKnotOptions& o) {
  o.check();
  auto curve = [&](double t) {
    const double r = o.major + o.minor * std::cos(o.q * t);
    return Eigen::Vector3d(r * std::cos(o.p * t), r * std::sin(o.p * t), o.minor * std::sin(o.q * t));
  };
  PolygonSoup s;
  s.points.reserve(std::size_t(o.segments) * o.sides);
  std::vector<Eigen::Vector3d> centre(o.segments);
  for (int i = 0; i < o.segments; ++i) {
    const double t = 2 * M_PI * i / o.segments;
    const Eigen::Vector3d c = curve(t), c2 = curve(t + 1e-3);
    // A frame along the curve (as in three.js's TorusKnotGeometry): tangent, and the sum of two
    // nearby points, which stays away from the tangent for a curve on a torus.
    const Eigen::Vector3d T = (c2 - c).normalized();
    const Eigen::Vector3d B = T.cross(c2 + c).normalized();
    const Eigen::Vector3d N = B.cross(T);
    centre[i] = c;
    for (int j = 0; j < o.sides; ++j) {
      const double a = 2 * M_PI * j / o.sides;
      s.points.push_back((c + o.tube * (std::cos(a) * N + std::sin(a) * B)).cast<float>());
    }
  }
  const auto at = [&](int i, int j) { return std::int64_t((i % o.segments) * o.sides + (j % o.sides)); };
  for (int i = 0; i < o.segments; ++i) {
    const Eigen::Vector3d mid = 0.5 * (centre[i] + centre[(i + 1) % o.segments]);
    for (int j = 0; j < o.sides; ++j) {
      add_outward(s, at(i, j), at(i + 1, j), at(i + 1, j + 1), mid);
      add_outward(s, at(i, j), at(i + 1, j + 1), at(i, j + 1), mid);
    }
  }
  return s;
}

}  // namespace ss::mesh
