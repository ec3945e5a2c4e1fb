// The frame sources of analogy_render --frames (ss/sequence/sequence.hpp): a turntable (--orbit), a
// camera path (--camera-path) and a deforming mesh (--mesh-sequence).
#pragma once

#include <cstddef>
#include <vector>

#include "ss/mesh/sequence.hpp"
#include "ss/render/camera_path.hpp"
#include "ss/sequence/sequence.hpp"

namespace ss::sequence {

// A turntable: one mesh, frame i at azimuth start.azimuth + i * degrees / frames (360 loops), framed
// as a still at that azimuth would be. Throws std::invalid_argument naming `frames` (1 or more) or
// `orbit` (finite), or the camera's field.
class Orbit : public FrameSource {
 public:
  Orbit(const mesh::Mesh& mesh, const render::CameraOptions& start, double degrees, std::size_t frames);
  std::size_t frame_count() const override { return frames_; }
  const mesh::Mesh& mesh(std::size_t) override { return mesh_; }
  render::CameraOptions camera_options(std::size_t index) const override;
  render::Camera camera(std::size_t index) override;

 private:
  const mesh::Mesh& mesh_;
  render::CameraOptions start_;
  double degrees_;
  std::size_t frames_;
};

// One mesh seen along a camera path: frame i's camera is render::frames(path, frames, base, fps)[i],
// framed as a still with that camera would be. Throws what render::frames throws.
class PathFrames : public FrameSource {
 public:
  PathFrames(const mesh::Mesh& mesh, const render::CameraPath& path, const render::CameraOptions& base,
             std::size_t frames, double fps);
  std::size_t frame_count() const override { return cameras_.size(); }
  const mesh::Mesh& mesh(std::size_t) override { return mesh_; }
  render::CameraOptions camera_options(std::size_t index) const override { return cameras_.at(index); }
  render::Camera camera(std::size_t index) override;

 private:
  const mesh::Mesh& mesh_;
  std::vector<render::CameraOptions> cameras_;
};

// A deforming mesh seen by one camera, framed once around every frame's vertices
// (MeshSequence::bounding_sphere), so that the picture does not breathe with the deformation.
class MeshFrames : public FrameSource {
 public:
  MeshFrames(const mesh::MeshSequence& meshes, const render::CameraOptions& camera);
  std::size_t frame_count() const override { return static_cast<std::size_t>(meshes_.size()); }
  const mesh::Mesh& mesh(std::size_t index) override;
  render::CameraOptions camera_options(std::size_t) const override { return options_; }
  render::Camera camera(std::size_t) override { return camera_; }

 private:
  const mesh::MeshSequence& meshes_;
  render::CameraOptions options_;
  render::Camera camera_;
  mesh::Mesh held_[2];  // the latest frame asked for and the one before it
  std::size_t latest_ = static_cast<std::size_t>(-1);
};

}  // namespace ss::sequence
