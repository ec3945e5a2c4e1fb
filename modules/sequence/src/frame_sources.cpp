#include "ss/sequence/frame_sources.hpp"

#include <cmath>

#include "ss/core/check.hpp"

namespace ss::sequence {

Orbit::Orbit(const mesh::Mesh& mesh, const render::CameraOptions& start, double degrees, std::size_t frames)
    : mesh_(mesh), start_(start), degrees_(degrees), frames_(frames) {
  check_arg(frames >= 1, "frames", static_cast<double>(frames), "1 or more");
  check_arg(std::isfinite(degrees), "orbit", degrees, "a finite angle in degrees");
  start.check();
}

render::CameraOptions Orbit::camera_options(std::size_t index) const {
  render::CameraOptions c = start_;
  c.azimuth = start_.azimuth + static_cast<double>(index) * degrees_ / static_cast<double>(frames_);
  return c;
}

render::Camera Orbit::camera(std::size_t index) { return render::frame(mesh_.bounding_sphere(), camera_options(index)); }

PathFrames::PathFrames(const mesh::Mesh& mesh, const render::CameraPath& path, const render::CameraOptions& base,
                       std::size_t frames, double fps)
    : mesh_(mesh) {
  check_arg(frames >= 1, "frames", static_cast<double>(frames), "1 or more");
  cameras_ = render::frames(path, static_cast<int>(frames), base, fps);
}

render::Camera PathFrames::camera(std::size_t index) { return render::frame(mesh_.bounding_sphere(), cameras_.at(index)); }

MeshFrames::MeshFrames(const mesh::MeshSequence& meshes, const render::CameraOptions& camera)
    : meshes_(meshes), options_(camera), camera_(render::frame(meshes.bounding_sphere(), camera)) {
  camera.check();
}

const mesh::Mesh& MeshFrames::mesh(std::size_t index) {
  mesh::Mesh& slot = held_[index % 2];
  if (index != latest_) {
    slot = meshes_.frame(static_cast<int>(index));
    latest_ = index;
  }
  return slot;
}

}  // namespace ss::sequence
