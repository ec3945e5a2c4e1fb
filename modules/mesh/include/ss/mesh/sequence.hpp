// A mesh sequence: one file per frame of a deforming animation (analogy_render --mesh-sequence
// PATTERN), named by a printf-style pattern ("walk_%04d.obj": ss/core/frame_pattern.hpp), in any
// format load() reads. Every frame must have the same vertices in the same order and the same faces
// (the same corners in the same order); only the positions move.
//
// The first frame is built as load() builds a mesh (welding, dropped degenerate faces, inside-out
// parts turned, crease splits, normals), and its render vertices and triangles serve every frame: a
// later frame's render vertex takes the position of the same file vertex the first frame's was made
// from, and the normals are recomputed on those triangles with the same weights. Welding, dropping
// and splitting look at positions, so deciding them anew per frame could change the vertex order or
// count between frames; deciding them once keeps the order, so that the exact motion between two
// frames (ss/render/motion.hpp, which needs the same triangles) is defined. Where a later frame's
// faces around a vertex have no area left, the vertex keeps the first frame's normal.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ss/mesh/mesh.hpp"

namespace ss::mesh {

struct SequenceOptions {
  int start = -1;  // the first frame's number in the file names; -1: 0 if that file exists, else 1
  int frames = 0;  // how many frames; 0: every file from `start` up to the first number with none

  // Throws std::invalid_argument naming the field unless start >= -1 and frames >= 0.
  void check() const;
};

// The files of a sequence, frame by frame. Throws std::invalid_argument for a pattern without
// exactly one %d conversion (or with another % sequence), ss::InputError
// "mesh sequence '<pattern>': ..." naming the first file that is missing or not a regular file
// (with a given `frames`, every one of them must exist), or both candidates for the first frame.
std::vector<std::string> sequence_files(const std::string& pattern, const SequenceOptions& options = {});

class MeshSequence {
 public:
  // Reads every frame's file (sequence_files) and checks it against the first before returning:
  // a frame whose vertex count, face count or face corners differ from the first's, or with a
  // non-finite coordinate, is refused with ss::InputError naming its file and the first's. Keeps
  // each frame's vertex positions (12 bytes a vertex a frame), not its mesh.
  static MeshSequence load(const std::string& pattern, const SequenceOptions& options = {},
                           const LoadOptions& load_options = {});
  // The same from soups already read (generated or tested sequences); `sources` name the frames.
  static MeshSequence from_soups(const std::vector<PolygonSoup>& soups, const std::vector<std::string>& sources,
                                 const LoadOptions& load_options = {}, const std::string& name = "mesh sequence");

  int size() const { return static_cast<int>(points_.size()); }
  const std::vector<std::string>& sources() const { return sources_; }
  // Frame i's mesh (0 <= i < size(); std::invalid_argument otherwise): the first frame's triangles
  // and render vertices, frame i's positions and normals.
  Mesh frame(int i) const;
  // A sphere around every frame's vertices (the centre of their common bounding box): one camera
  // framing for the whole sequence, so that the picture does not breathe with the deformation.
  Sphere bounding_sphere() const;

 private:
  Mesh first_;
  std::vector<std::uint32_t> input_vertex_;           // the file vertex of each render vertex
  std::vector<std::vector<Eigen::Vector3f>> points_;  // each frame's file vertices, as read
  std::vector<std::string> sources_;
  LoadOptions options_;
};

// A deforming mesh given one frame at a time (a host program's evaluated mesh, frame after frame):
// the first frame is built as build() builds it, and a later frame with the same number of points
// and the same faces (the same corners in the same order) is posed on that build's render vertices
// and triangles, as MeshSequence::frame poses a later frame, so that the exact motion between the
// frames is defined. A frame with other points or faces (the host's topology changed) is built
// anew, and serves the frames after it. Throws what build() throws, and ss::InputError naming
// `source` for a posed frame with a non-finite coordinate.
class DeformingMesh {
 public:
  explicit DeformingMesh(const LoadOptions& options = {});
  Mesh frame(const PolygonSoup& soup, const std::string& source = "mesh");
  // Whether the latest frame was built anew (the first frame, or other points or faces).
  bool rebuilt() const { return rebuilt_; }

 private:
  LoadOptions options_;
  std::size_t points_ = 0;
  std::vector<std::uint32_t> face_sizes_;
  std::vector<std::int64_t> face_indices_;
  Mesh first_;
  std::vector<std::uint32_t> input_vertex_;
  bool built_ = false, rebuilt_ = false;
};

}  // namespace ss::mesh
