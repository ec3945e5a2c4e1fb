#include "ss/mesh/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <Eigen/Geometry>

#include "ss/core/check.hpp"
#include "ss/core/frame_pattern.hpp"

namespace ss::mesh {

namespace {

bool is_file(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string corners_text(const PolygonSoup& soup, std::size_t first, std::uint32_t size) {
  std::string s;
  for (std::uint32_t j = 0; j < size; ++j) s += (j ? " " : "") + std::to_string(soup.face_indices[first + j]);
  return s;
}

// Refuses `soup` (frame `k`) unless its vertices and faces match the first frame's.
void check_same_topology(const PolygonSoup& first, const PolygonSoup& soup, const std::string& name,
                         const std::string& first_source, const std::string& source) {
  const auto fail = [&](const std::string& problem) { fail_input("mesh sequence", name, problem); };
  const std::string against = "; the first frame (" + first_source + ") has ";
  if (soup.points.size() != first.points.size()) {
    fail(source + " has " + std::to_string(soup.points.size()) + " vertices" + against +
         std::to_string(first.points.size()) + " (every frame needs the same vertices in the same order)");
  }
  if (soup.face_sizes.size() != first.face_sizes.size()) {
    fail(source + " has " + std::to_string(soup.face_sizes.size()) + " faces" + against +
         std::to_string(first.face_sizes.size()) + " (every frame needs the same faces)");
  }
  std::size_t k = 0;
  for (std::size_t f = 0; f < first.face_sizes.size(); ++f) {
    const std::uint32_t n = first.face_sizes[f];
    if (soup.face_sizes[f] != n || !std::equal(first.face_indices.begin() + std::ptrdiff_t(k),
                                               first.face_indices.begin() + std::ptrdiff_t(k + n),
                                               soup.face_indices.begin() + std::ptrdiff_t(k))) {
      fail(source + ": face " + std::to_string(f) + " has corners " + corners_text(soup, k, soup.face_sizes[f]) +
           against + "corners " + corners_text(first, k, n) + " (every frame needs the same faces)");
    }
    k += n;
  }
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    if (!soup.points[i].allFinite()) fail(source + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
}

// The file's axes to ours, as build() turns them.
Eigen::Vector3f turned(const Eigen::Vector3f& p, UpAxis up) {
  return up == UpAxis::Z ? Eigen::Vector3f(p.x(), p.z(), -p.y()) : p;
}

}  // namespace

void SequenceOptions::check() const {
  check_arg(start >= -1, "start", start, "a frame number, 0 or more (or -1: 0 if its file exists, else 1)");
  check_arg(frames >= 0, "frames", frames, "0 (every file there is) or more");
}

std::vector<std::string> sequence_files(const std::string& pattern, const SequenceOptions& options) {
  options.check();
  const FramePattern names(pattern, "mesh sequence");
  const auto fail = [&](const std::string& problem) { fail_input("mesh sequence", pattern, problem); };
  long long start = options.start;
  if (start < 0) {
    if (is_file(names.path(0))) start = 0;
    else if (is_file(names.path(1))) start = 1;
    else fail("no first frame: neither " + names.path(0) + " nor " + names.path(1) + " exists");
  }
  std::vector<std::string> files;
  if (options.frames > 0) {
    for (int i = 0; i < options.frames; ++i) {
      const std::string f = names.path(start + i);
      if (!is_file(f)) {
        fail(f + " (frame " + std::to_string(i) + " of " + std::to_string(options.frames) + ") " +
             (std::filesystem::exists(f) ? "is not a regular file" : "does not exist"));
      }
      files.push_back(f);
    }
    return files;
  }
  if (!is_file(names.path(start))) fail("the first frame " + names.path(start) + " does not exist");
  for (long long n = start; is_file(names.path(n)); ++n) files.push_back(names.path(n));
  return files;
}

MeshSequence MeshSequence::load(const std::string& pattern, const SequenceOptions& options, const LoadOptions& load_options) {
  load_options.check();
  const std::vector<std::string> files = sequence_files(pattern, options);  // every file exists before any is read
  std::vector<PolygonSoup> soups;
  soups.reserve(files.size());
  for (const std::string& f : files) {
    soups.push_back(read_soup(f));
    if (soups.size() > 1) check_same_topology(soups.front(), soups.back(), pattern, files.front(), f);
    if (soups.size() > 1) {  // only the positions are kept past the first frame
      soups.back().face_sizes = {};
      soups.back().face_indices = {};
    }
  }
  MeshSequence seq;
  seq.sources_ = files;
  seq.options_ = load_options;
  seq.first_ = build(soups.front(), load_options, files.front(), seq.input_vertex_);
  for (PolygonSoup& s : soups) seq.points_.push_back(std::move(s.points));
  return seq;
}

MeshSequence MeshSequence::from_soups(const std::vector<PolygonSoup>& soups, const std::vector<std::string>& sources,
                                      const LoadOptions& load_options, const std::string& name) {
  load_options.check();
  check_arg(!soups.empty(), "soups", "none", "at least one frame");
  check_arg(sources.size() == soups.size(), "sources size", sources.size(), "one name per soup (" + std::to_string(soups.size()) + ")");
  for (std::size_t k = 1; k < soups.size(); ++k) check_same_topology(soups[0], soups[k], name, sources[0], sources[k]);
  MeshSequence seq;
  seq.sources_ = sources;
  seq.options_ = load_options;
  seq.first_ = build(soups.front(), load_options, sources.front(), seq.input_vertex_);
  for (const PolygonSoup& s : soups) seq.points_.push_back(s.points);
  return seq;
}

namespace {

// The normals of `m` (positions set, in the file's axes) as build() makes them: each corner's face
// normal weighted by its angle or the face's area, summed over the corners of a render vertex in
// corner order; a face with no area gives none. Writes `fallback`'s normal (the first frame's,
// turned back to the file's axes) where a vertex got none.
void recompute_normals(Mesh& m, NormalMode mode, const Mesh& fallback, UpAxis up) {
  const std::size_t n = m.positions.size();
  std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
  std::vector<char> set(n, 0);
  m.normals.resize(n);
  for (const auto& tri : m.triangles) {
    const Eigen::Vector3d p[3] = {m.positions[tri[0]].cast<double>(), m.positions[tri[1]].cast<double>(),
                                  m.positions[tri[2]].cast<double>()};
    const Eigen::Vector3d cross = (p[1] - p[0]).cross(p[2] - p[0]);
    const double area2 = cross.norm();
    if (!(area2 > 0) || !std::isfinite(area2)) continue;  // no area in this frame: no direction to give
    const Eigen::Vector3d normal = cross / area2;
    for (int k = 0; k < 3; ++k) {
      if (mode == NormalMode::Face) {  // each render vertex has one face
        m.normals[tri[k]] = normal.cast<float>();
        set[tri[k]] = 1;
        continue;
      }
      double weight = area2;
      if (mode == NormalMode::Angle) {
        const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
        weight = std::atan2(u.cross(v).norm(), u.dot(v));
      }
      sum[tri[k]] += weight * normal;
    }
  }
  for (std::size_t r = 0; r < n; ++r) {
    if (mode == NormalMode::Face) {
      if (set[r]) continue;
    } else if (const double len = sum[r].norm(); len > 1e-12) {
      m.normals[r] = Eigen::Vector3d(sum[r] / len).cast<float>();
      continue;
    }
    const Eigen::Vector3f kept = fallback.normals[r];
    m.normals[r] = up == UpAxis::Z ? Eigen::Vector3f(kept.x(), -kept.z(), kept.y()) : kept;
  }
}

}  // namespace

namespace {

// `first`'s triangles and render vertices at `points` (its soup's points in another frame, the
// file's axes), the normals made again on them.
Mesh posed(const Mesh& first, const std::vector<std::uint32_t>& input_vertex, const std::vector<Eigen::Vector3f>& points,
           const LoadOptions& options, const std::string& source) {
  Mesh m;
  m.triangles = first.triangles;
  m.report = first.report;
  m.report.source = source;
  m.positions.resize(first.positions.size());
  for (std::size_t r = 0; r < m.positions.size(); ++r) m.positions[r] = points[input_vertex[r]];  // the file's axes
  recompute_normals(m, options.normals, first, options.up_axis);
  if (options.up_axis == UpAxis::Z) {
    for (auto* v : {&m.positions, &m.normals})
      for (Eigen::Vector3f& p : *v) p = turned(p, UpAxis::Z);
  }
  return m;
}

}  // namespace

Mesh MeshSequence::frame(int i) const {
  check_arg(i >= 0 && i < size(), "frame", i, "0 to " + std::to_string(size() - 1));
  if (i == 0) return first_;
  return posed(first_, input_vertex_, points_[static_cast<std::size_t>(i)], options_, sources_[static_cast<std::size_t>(i)]);
}

DeformingMesh::DeformingMesh(const LoadOptions& options) : options_(options) { options_.check(); }

Mesh DeformingMesh::frame(const PolygonSoup& soup, const std::string& source) {
  rebuilt_ = !(built_ && soup.points.size() == points_ && soup.face_sizes == face_sizes_ &&
               soup.face_indices == face_indices_);
  if (rebuilt_) {
    built_ = false;  // until the build succeeds
    first_ = build(soup, options_, source, input_vertex_);
    points_ = soup.points.size();
    face_sizes_ = soup.face_sizes;
    face_indices_ = soup.face_indices;
    built_ = true;
    return first_;
  }
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    if (!soup.points[i].allFinite()) fail_input("mesh", source, "vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  return posed(first_, input_vertex_, soup.points, options_, source);
}

Sphere MeshSequence::bounding_sphere() const {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& points : points_) {
    for (const std::uint32_t v : input_vertex_) {
      const Eigen::Vector3f p = turned(points[v], options_.up_axis);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  Sphere s;
  s.center = 0.5f * (lo + hi);
  double r2 = 0;
  for (const auto& points : points_) {
    for (const std::uint32_t v : input_vertex_) {
      r2 = std::max(r2, (turned(points[v], options_.up_axis) - s.center).cast<double>().squaredNorm());
    }
  }
  s.radius = float(std::sqrt(r2));
  return s;
}

}  // namespace ss::mesh
