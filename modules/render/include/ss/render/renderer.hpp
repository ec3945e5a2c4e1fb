// Off-screen G-buffer rendering with OSMesa (Mesa's llvmpipe: OpenGL 4.5 core on the CPU).
//
// One Renderer owns one OSMesa context, created in the constructor and destroyed with it; render()
// can be called any number of times, at any size. A Renderer is not thread-safe: one thread at a
// time may use it. It may move between threads (each render makes its context current on the
// calling thread and releases it after), as a server's sessions move between its pool's threads.
#pragma once

#include <memory>
#include <string>

#include "ss/core/gbuffer.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera.hpp"
#include "ss/render/surface.hpp"

namespace ss::render {

// OSMesa starts threads of its own, read from the environment once per process, at its first
// context: llvmpipe's rasterisers (LP_NUM_THREADS, by default every core), which draw while the
// calling thread waits for the pixels, and the shader cache's writer (a thread that stores newly
// compiled shaders on disk). Sets `rasterisers` of them (0: the calling thread draws) and, when
// `shader_cache` is false, no cache (each process compiles its shaders again, about 30 ms of CPU
// at its first frame). A setting the environment already has is kept. Call it before the
// process's first Renderer, while no other thread reads the environment. Throws
// std::invalid_argument for a negative count.
void limit_renderer_threads(int rasterisers, bool shader_cache);

class Renderer {
 public:
  // Creates the OSMesa context (OpenGL 4.5 core profile) and compiles the shaders.
  // Throws std::runtime_error if OSMesa cannot provide such a context.
  Renderer();
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The G-buffer of `mesh` seen by a camera framing its bounding sphere: camera-space unit normals
  // (interpolated vertex normals, renormalised per pixel; back faces show their reverse side),
  // eye-space depth, a mask exact against the normals (one sample per pixel, no multisampling),
  // and the silhouette band of `band` px. Throws std::invalid_argument for a bad mesh, options or
  // band, std::runtime_error if OpenGL fails.
  GBuffer render(const mesh::Mesh& mesh, const CameraOptions& options = {}, int band = kDefaultBand);
  // The same with a camera placed by the caller (see frame()).
  GBuffer render(const mesh::Mesh& mesh, const Camera& camera, int band = kDefaultBand);
  // The same, and in `surface` which triangle each pixel centre shows and where on it: what the
  // exact motion to another view or vertex set is computed from (ss/render/motion.hpp). The
  // G-buffer is the same as without it. `surface`'s buffers are reused when no other cv::Mat shares
  // them, so a sequence keeps one SurfaceMap per frame it holds.
  GBuffer render(const mesh::Mesh& mesh, const Camera& camera, int band, SurfaceMap& surface);

  // GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Core Profile) Mesa 22.3.6".
  std::string description() const;

 private:
  static void check_camera(const Camera& camera, int band);
  GBuffer draw_checked(const mesh::Mesh& mesh, const Camera& camera, int band, SurfaceMap* surface);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ss::render
