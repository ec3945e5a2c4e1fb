// From a polygon soup to a renderable mesh: checks, welding, fan triangulation, degenerate
// triangles, edge statistics and vertex normals (angle- or area-weighted, with optional creases).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include <Eigen/Geometry>

#include "ss/core/check.hpp"
#include "ss/mesh/mesh.hpp"

namespace ss::mesh {

namespace {

using Tri = std::array<std::uint32_t, 3>;

std::string vec_text(const Eigen::Vector3f& p) {
  std::ostringstream os;
  os << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return os.str();
}

// Union-find whose roots are the smallest member, so grouping is independent of union order.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent_[b] = a;
    else parent_[a] = b;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// For every point, the index of the earliest point within `tol` of it (itself if none).
// tol == 0 merges exactly equal positions only.
std::vector<std::uint32_t> weld_map(const std::vector<Eigen::Vector3f>& pts, double tol) {
  const std::size_t n = pts.size();
  std::vector<std::uint32_t> rep(n);
  auto bits = [](float v) {
    if (v == 0.f) v = 0.f;  // -0 and +0 are the same place
    std::uint32_t b;
    std::memcpy(&b, &v, 4);
    return std::uint64_t(b);
  };
  if (tol <= 0) {
    struct Hash {
      std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
        return std::hash<std::uint64_t>()(k[0] * 0x9E3779B97F4A7C15ull ^ (k[1] << 21) ^ (k[2] << 42) ^ k[2]);
      }
    };
    std::unordered_map<std::array<std::uint64_t, 3>, std::uint32_t, Hash> seen;
    seen.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto [it, fresh] = seen.try_emplace({bits(pts[i].x()), bits(pts[i].y()), bits(pts[i].z())}, std::uint32_t(i));
      rep[i] = it->second;
    }
    return rep;
  }
  // A grid of cells of size tol: a point's neighbours within tol lie in the 27 cells around it.
  auto cell_of = [tol](const Eigen::Vector3f& p) {
    return Eigen::Vector3i(int(std::floor(p.x() / tol)), int(std::floor(p.y() / tol)), int(std::floor(p.z() / tol)));
  };
  auto key = [](int x, int y, int z) {
    return (std::uint64_t(std::uint32_t(x) & 0x1FFFFF) << 42) | (std::uint64_t(std::uint32_t(y) & 0x1FFFFF) << 21) |
           std::uint64_t(std::uint32_t(z) & 0x1FFFFF);
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(n);
  const double tol2 = tol * tol;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i c = cell_of(pts[i]);
    std::uint32_t best = std::uint32_t(i);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find(key(c.x() + dx, c.y() + dy, c.z() + dz));
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second) {
            if (j < best && (pts[i].cast<double>() - pts[j].cast<double>()).squaredNorm() <= tol2) best = j;
          }
        }
    rep[i] = best;
    if (best == i) grid[key(c.x(), c.y(), c.z())].push_back(std::uint32_t(i));
  }
  return rep;
}

// Zero area in practice: the cross product is below 1e-12 of the longest edge squared (this also
// catches coincident corners).
bool degenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e0 = b - a, e1 = c - a, e2 = c - b;
  const double longest = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
  return !(e0.cross(e1).norm() > 1e-12 * longest);
}

struct EdgeUse {
  std::uint64_t key;      // (min << 32) | max
  std::uint32_t corner;   // 3 * triangle + corner of the edge's first vertex in the triangle
  bool forward;           // the triangle runs the edge from min to max
};

// Every triangle's three edges, sorted so that the uses of one edge are adjacent.
std::vector<EdgeUse> edge_uses(const std::vector<Tri>& tris) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      uses.push_back({(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), std::uint32_t(3 * t + k), a < b});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.corner < y.corner;
  });
  return uses;
}

void count_edges(const std::vector<EdgeUse>& uses, MeshReport& rep) {
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    const std::size_t count = j - i;
    if (count == 1) ++rep.boundary_edges;
    else if (count > 2) ++rep.nonmanifold_edges;
    else if (uses[i].forward == uses[i + 1].forward) ++rep.misoriented_edges;
    i = j;
  }
}

}  // namespace

std::string_view to_string(NormalMode m) {
  switch (m) {
    case NormalMode::Angle: return "angle";
    case NormalMode::Area: return "area";
    case NormalMode::Face: return "face";
  }
  return "?";
}

NormalMode parse_normal_mode(std::string_view s, std::string_view field) {
  if (s == "angle") return NormalMode::Angle;
  if (s == "area") return NormalMode::Area;
  if (s == "face") return NormalMode::Face;
  fail_arg(field, to_display(s), "one of angle, area, face");
}

void LoadOptions::check() const {
  check_arg(std::isfinite(weld_tolerance) && weld_tolerance >= 0 && weld_tolerance <= 0.01, "weld_tolerance",
            weld_tolerance, "a fraction of the bounding-box diagonal in [0, 0.01]");
  check_arg(std::isfinite(crease_angle_deg) && crease_angle_deg > 0 && crease_angle_deg <= 180, "crease_angle_deg",
            crease_angle_deg, "degrees in (0, 180]; 180 keeps every edge smooth");
  check_arg(normals == NormalMode::Angle || normals == NormalMode::Area || normals == NormalMode::Face, "normals",
            int(normals), "angle, area or face");
  check_arg(up_axis == UpAxis::Y || up_axis == UpAxis::Z, "up_axis", int(up_axis), "y or z");
}

std::string_view to_string(UpAxis a) { return a == UpAxis::Z ? "z" : "y"; }

UpAxis parse_up_axis(std::string_view s, std::string_view field) {
  if (s == "y") return UpAxis::Y;
  if (s == "z") return UpAxis::Z;
  fail_arg(field, to_display(s), "y or z");
}

std::string MeshReport::summary() const {
  std::ostringstream os;
  os << source << ": " << vertices << " vertices, " << faces << " triangles";
  if (triangulated_polygons) os << " (" << triangulated_polygons << " polygons triangulated)";
  os << ", " << boundary_edges << " boundary edges, " << nonmanifold_edges << " non-manifold edges"
     << (closed ? " (closed)" : "");
  if (misoriented_edges) os << ", " << misoriented_edges << " misoriented edges";
  if (degenerate_dropped) os << ", " << degenerate_dropped << " degenerate faces dropped";
  if (inverted_components_flipped) os << ", " << inverted_components_flipped << " inside-out parts turned";
  if (welded_vertices) os << ", " << welded_vertices << " vertices welded";
  if (unreferenced_vertices) os << ", " << unreferenced_vertices << " unreferenced vertices dropped";
  return os.str();
}

Sphere Mesh::bounding_sphere() const {
  Sphere s;
  if (positions.empty()) return s;
  Eigen::Vector3f lo = positions[0], hi = positions[0];
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  s.center = 0.5f * (lo + hi);
  double r2 = 0;
  for (const auto& p : positions) r2 = std::max(r2, (p - s.center).cast<double>().squaredNorm());
  s.radius = float(std::sqrt(r2));
  return s;
}

void Mesh::check() const {
  check_arg(!triangles.empty(), "mesh.triangles", "empty", "at least one triangle");
  check_arg(normals.size() == positions.size(), "mesh.normals size", normals.size(),
            "one normal per position (" + std::to_string(positions.size()) + ")");
  check_arg(positions.size() <= std::numeric_limits<std::uint32_t>::max(), "mesh.positions size", positions.size(),
            "fewer than 2^32");
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite()) fail_arg("mesh.positions[" + std::to_string(i) + "]", vec_text(positions[i]), "finite");
    const float len = normals[i].norm();
    if (!(std::abs(len - 1.f) <= 1e-3f)) fail_arg("mesh.normals[" + std::to_string(i) + "]", vec_text(normals[i]), "a unit vector");
  }
  const std::size_t n = positions.size();
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (std::uint32_t v : triangles[t]) {
      if (v >= n) fail_arg("mesh.triangles[" + std::to_string(t) + "]", std::to_string(v), "indices below " + std::to_string(n));
    }
  }
}

void PolygonSoup::add_face(std::initializer_list<std::int64_t> corners) {
  face_sizes.push_back(std::uint32_t(corners.size()));
  face_indices.insert(face_indices.end(), corners.begin(), corners.end());
}

void PolygonSoup::add_triangle(std::int64_t a, std::int64_t b, std::int64_t c) {
  face_sizes.push_back(3);
  face_indices.insert(face_indices.end(), {a, b, c});
}

void PolygonSoup::append(const PolygonSoup& other, const Eigen::Vector3f& offset) {
  const auto base = std::int64_t(points.size());
  for (const auto& p : other.points) points.push_back(p + offset);
  face_sizes.insert(face_sizes.end(), other.face_sizes.begin(), other.face_sizes.end());
  for (std::int64_t i : other.face_indices) face_indices.push_back(i + base);
  parser_dropped += other.parser_dropped;
}

PolygonSoup to_soup(const Mesh& mesh) {
  PolygonSoup s;
  s.points = mesh.positions;
  for (const Tri& t : mesh.triangles) s.add_triangle(t[0], t[1], t[2]);
  return s;
}

Mesh build(const PolygonSoup& soup, const LoadOptions& options, const std::string& source) {
  std::vector<std::uint32_t> unused;
  return build(soup, options, source, unused);
}

Mesh build(const PolygonSoup& soup, const LoadOptions& options, const std::string& source,
           std::vector<std::uint32_t>& input_vertex) {
  options.check();
  const std::size_t n_in = soup.points.size();
  MeshReport rep;
  rep.source = source;
  rep.input_vertices = n_in;
  rep.input_faces = soup.face_sizes.size();
  rep.degenerate_dropped = soup.parser_dropped;
  if (soup.face_sizes.empty()) {
    fail_input("mesh", source, "has no faces (" + std::to_string(n_in) + " vertices, 0 faces)");
  }
  const std::size_t corners = std::accumulate(soup.face_sizes.begin(), soup.face_sizes.end(), std::size_t(0));
  check_arg(corners == soup.face_indices.size(), "soup.face_indices size", soup.face_indices.size(),
            "the sum of face_sizes (" + std::to_string(corners) + ")");
  if (n_in > std::numeric_limits<std::uint32_t>::max() - 1) fail_input("mesh", source, "has more than 2^32 vertices");

  for (std::size_t i = 0; i < n_in; ++i) {
    if (!soup.points[i].allFinite()) {
      fail_input("mesh", source, "vertex " + std::to_string(i) + " has a non-finite coordinate " + vec_text(soup.points[i]));
    }
  }
  {
    std::size_t k = 0;
    for (std::size_t f = 0; f < soup.face_sizes.size(); ++f) {
      for (std::uint32_t j = 0; j < soup.face_sizes[f]; ++j, ++k) {
        const std::int64_t v = soup.face_indices[k];
        if (v < 0 || std::uint64_t(v) >= n_in) {
          fail_input("mesh", source,
                     "face " + std::to_string(f) + " refers to vertex index " + std::to_string(v) +
                         " (0-based), out of range for " + std::to_string(n_in) + " vertices");
        }
      }
    }
  }

  // Welding: every vertex maps to the earliest one within the tolerance.
  std::vector<std::uint32_t> rep_of(n_in);
  if (options.weld && n_in > 0) {
    Eigen::Vector3f lo = soup.points[0], hi = soup.points[0];
    for (const auto& p : soup.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double diag = (hi - lo).cast<double>().norm();
    rep_of = weld_map(soup.points, options.weld_tolerance * diag);
  } else {
    std::iota(rep_of.begin(), rep_of.end(), 0u);
  }
  for (std::size_t i = 0; i < n_in; ++i) rep.welded_vertices += rep_of[i] != i;

  // Fan triangulation; degenerate triangles are dropped and counted.
  std::vector<Tri> tris;
  tris.reserve(corners >= 2 * soup.face_sizes.size() ? corners - 2 * soup.face_sizes.size() : 0);
  {
    std::size_t k = 0;
    for (std::uint32_t size : soup.face_sizes) {
      const std::size_t first = k;
      k += size;
      if (size < 3) {
        ++rep.degenerate_dropped;
        continue;
      }
      if (size > 3) ++rep.triangulated_polygons;
      const std::uint32_t a = rep_of[std::size_t(soup.face_indices[first])];
      for (std::uint32_t j = 1; j + 1 < size; ++j) {
        const std::uint32_t b = rep_of[std::size_t(soup.face_indices[first + j])];
        const std::uint32_t c = rep_of[std::size_t(soup.face_indices[first + j + 1])];
        if (a == b || b == c || a == c ||
            degenerate(soup.points[a].cast<double>(), soup.points[b].cast<double>(), soup.points[c].cast<double>())) {
          ++rep.degenerate_dropped;
          continue;
        }
        tris.push_back({a, b, c});
      }
    }
  }
  if (tris.empty()) {
    fail_input("mesh", source,
               "has no faces left: all " + std::to_string(rep.degenerate_dropped) + " faces are degenerate (zero area)");
  }

  // Keep only the vertices the triangles use, in their input order.
  std::vector<std::uint32_t> new_index(n_in, std::numeric_limits<std::uint32_t>::max());
  for (const Tri& t : tris)
    for (std::uint32_t v : t) new_index[v] = 0;
  std::vector<Eigen::Vector3f> pos;
  std::vector<std::uint32_t> kept;  // the input point of each of pos
  for (std::size_t i = 0; i < n_in; ++i) {
    if (new_index[i] == 0) {
      new_index[i] = std::uint32_t(pos.size());
      pos.push_back(soup.points[i]);
      kept.push_back(std::uint32_t(i));
    } else if (rep_of[i] == i) {
      ++rep.unreferenced_vertices;
    }
  }
  for (Tri& t : tris)
    for (std::uint32_t& v : t) v = new_index[v];
  rep.vertices = pos.size();
  rep.faces = tris.size();

  // Edge statistics. On a closed mesh, a component whose signed volume is negative is inside out
  // (every face reversed): it is turned the right way, so that normals point out and the renderer
  // may cull back faces.
  const std::size_t T = tris.size();
  std::vector<EdgeUse> uses = edge_uses(tris);
  count_edges(uses, rep);
  rep.closed = rep.boundary_edges == 0 && rep.nonmanifold_edges == 0 && rep.misoriented_edges == 0;
  if (rep.closed) {
    DisjointSets parts(T);
    for (std::size_t i = 0; i + 1 < uses.size(); i += 2) parts.unite(uses[i].corner / 3, uses[i + 1].corner / 3);
    Eigen::Vector3d lo = pos[0].cast<double>(), hi = lo;
    for (const auto& p : pos) {
      lo = lo.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
    const Eigen::Vector3d mid = 0.5 * (lo + hi);  // volumes about a nearby point lose less precision
    std::vector<double> volume(T, 0.0);
    for (std::size_t t = 0; t < T; ++t) {
      const Eigen::Vector3d a = pos[tris[t][0]].cast<double>() - mid, b = pos[tris[t][1]].cast<double>() - mid,
                            c = pos[tris[t][2]].cast<double>() - mid;
      volume[parts.find(std::uint32_t(t))] += a.dot(b.cross(c));
    }
    std::vector<char> flip_root(T, 0);
    for (std::size_t t = 0; t < T; ++t) {
      if (parts.find(std::uint32_t(t)) == t && volume[t] < 0) {
        flip_root[t] = 1;
        ++rep.inverted_components_flipped;
      }
    }
    if (rep.inverted_components_flipped > 0) {
      for (std::size_t t = 0; t < T; ++t)
        if (flip_root[parts.find(std::uint32_t(t))]) std::swap(tris[t][1], tris[t][2]);
      uses = edge_uses(tris);
    }
  }

  // Face normals, doubled areas and corner angles.
  std::vector<Eigen::Vector3d> fn(T);
  std::vector<double> weight(3 * T);
  for (std::size_t t = 0; t < T; ++t) {
    const Eigen::Vector3d p[3] = {pos[tris[t][0]].cast<double>(), pos[tris[t][1]].cast<double>(), pos[tris[t][2]].cast<double>()};
    const Eigen::Vector3d cr = (p[1] - p[0]).cross(p[2] - p[0]);
    const double area2 = cr.norm();
    fn[t] = cr / area2;
    for (int k = 0; k < 3; ++k) {
      if (options.normals == NormalMode::Area) {
        weight[3 * t + k] = area2;
      } else {
        const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
        weight[3 * t + k] = std::atan2(u.cross(v).norm(), u.dot(v));
      }
    }
  }

  // With creases, corners at the same vertex share a normal across every smooth edge.
  const bool creases = options.normals != NormalMode::Face && options.crease_angle_deg < 180;
  const double cos_crease = std::cos(options.crease_angle_deg * M_PI / 180.0);
  DisjointSets corner_sets(creases ? 3 * T : 0);
  if (creases) {
    for (std::size_t i = 0; i < uses.size();) {
      std::size_t j = i;
      while (j < uses.size() && uses[j].key == uses[i].key) ++j;
      if (j - i == 2 && uses[i].forward != uses[i + 1].forward) {
        const std::uint32_t c0 = uses[i].corner, c1 = uses[i + 1].corner;
        const std::uint32_t t0 = c0 / 3, t1 = c1 / 3;
        if (fn[t0].dot(fn[t1]) >= cos_crease) {
          // Triangle t0 runs the edge a -> b from corner c0; t1 runs b -> a from corner c1.
          const std::uint32_t c0_next = 3 * t0 + (c0 % 3 + 1) % 3, c1_next = 3 * t1 + (c1 % 3 + 1) % 3;
          corner_sets.unite(c0, c1_next);
          corner_sets.unite(c0_next, c1);
        }
      }
      i = j;
    }
  }

  // Render vertices and their normals.
  Mesh m;
  input_vertex.clear();
  if (options.normals == NormalMode::Face) {
    m.positions.reserve(3 * T);
    m.normals.reserve(3 * T);
    m.triangles.resize(T);
    input_vertex.reserve(3 * T);
    for (std::size_t t = 0; t < T; ++t) {
      for (int k = 0; k < 3; ++k) {
        m.triangles[t][k] = std::uint32_t(m.positions.size());
        m.positions.push_back(pos[tris[t][k]]);
        input_vertex.push_back(kept[tris[t][k]]);
        m.normals.push_back(fn[t].cast<float>());
      }
    }
  } else {
    // group[c]: the render vertex of corner c.
    std::vector<std::uint32_t> group(3 * T);
    std::size_t groups = 0;
    if (!creases) {
      for (std::size_t c = 0; c < 3 * T; ++c) group[c] = tris[c / 3][c % 3];
      groups = pos.size();
    } else {
      std::vector<std::uint32_t> id_of_root(3 * T, std::numeric_limits<std::uint32_t>::max());
      for (std::size_t c = 0; c < 3 * T; ++c) {
        const std::uint32_t r = corner_sets.find(std::uint32_t(c));
        if (id_of_root[r] == std::numeric_limits<std::uint32_t>::max()) id_of_root[r] = std::uint32_t(groups++);
        group[c] = id_of_root[r];
      }
    }
    std::vector<Eigen::Vector3d> sum(groups, Eigen::Vector3d::Zero());
    std::vector<std::uint32_t> first_corner(groups, std::numeric_limits<std::uint32_t>::max());
    m.positions.resize(groups);
    input_vertex.resize(groups);
    for (std::size_t c = 0; c < 3 * T; ++c) {
      const std::uint32_t g = group[c];
      sum[g] += weight[c] * fn[c / 3];
      if (first_corner[g] == std::numeric_limits<std::uint32_t>::max()) first_corner[g] = std::uint32_t(c);
      m.positions[g] = pos[tris[c / 3][c % 3]];
      input_vertex[g] = kept[tris[c / 3][c % 3]];
    }
    m.normals.resize(groups);
    for (std::size_t g = 0; g < groups; ++g) {
      const double len = sum[g].norm();
      // Faces around a vertex can cancel out (a needle); then the first face's normal stands in.
      m.normals[g] = (len > 1e-12 ? Eigen::Vector3d(sum[g] / len) : fn[first_corner[g] / 3]).cast<float>();
    }
    m.triangles.resize(T);
    for (std::size_t t = 0; t < T; ++t)
      for (int k = 0; k < 3; ++k) m.triangles[t][k] = group[3 * t + k];
  }
  if (options.up_axis == UpAxis::Z) {  // a proper rotation: orientation, volume and normals keep their meaning
    for (auto* v : {&m.positions, &m.normals})
      for (Eigen::Vector3f& p : *v) p = Eigen::Vector3f(p.x(), p.z(), -p.y());
  }
  rep.render_vertices = m.positions.size();
  m.report = rep;
  return m;
}

}  // namespace ss::mesh
