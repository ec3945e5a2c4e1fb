#include "ss/render/renderer.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1  // prototypes only for decltype below; every call goes through the table
#include <GL/osmesa.h>
#include <GL/glext.h>

#include "ss/core/check.hpp"
#include "surface_fill.hpp"

namespace ss::render {

namespace {

// Every GL entry point we use, fetched from OSMesa at context creation, so that calls reach this
// context's implementation even if another libGL is loaded in the process.
#define SS_GL_FUNCTIONS(X)                                                                          \
  X(glGetError) X(glGetString) X(glGetIntegerv) X(glViewport) X(glEnable) X(glDisable) X(glCullFace) X(glFrontFace) X(glDepthFunc) \
  X(glFinish) X(glPixelStorei) X(glReadPixels) X(glReadBuffer) X(glDrawBuffers) X(glClearBufferfv) X(glClearBufferiv)  \
  X(glGenFramebuffers) X(glBindFramebuffer) X(glDeleteFramebuffers) X(glCheckFramebufferStatus)      \
  X(glGenRenderbuffers) X(glBindRenderbuffer) X(glDeleteRenderbuffers) X(glRenderbufferStorage)      \
  X(glFramebufferRenderbuffer) X(glCreateShader) X(glShaderSource) X(glCompileShader)              \
  X(glGetShaderiv) X(glGetShaderInfoLog) X(glDeleteShader) X(glCreateProgram) X(glAttachShader)    \
  X(glLinkProgram) X(glGetProgramiv) X(glGetProgramInfoLog) X(glDeleteProgram) X(glUseProgram)     \
  X(glGetUniformLocation) X(glUniformMatrix4fv) X(glUniform3f) X(glUniform1i) X(glGenVertexArrays) X(glBindVertexArray)          \
  X(glDeleteVertexArrays) X(glGenBuffers) X(glBindBuffer) X(glBufferData) X(glBufferSubData) X(glDeleteBuffers)       \
  X(glVertexAttribPointer) X(glEnableVertexAttribArray) X(glDrawElements)

struct Gl {
#define SS_GL_MEMBER(name) decltype(&::name) name = nullptr;
  SS_GL_FUNCTIONS(SS_GL_MEMBER)
#undef SS_GL_MEMBER
};

const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view;
uniform mat4 projection;
out vec3 eye_normal;
void main() {
  eye_normal = mat3(view) * normal;  // the view is a rotation and a shift: its own normal matrix
  gl_Position = projection * (view * vec4(position, 1.0));
}
)";

// rgb: the camera-space normal (renormalised on readback); a: eye-space depth, > 0 wherever
// something was drawn. One varying only: llvmpipe's triangle setup cost grows with each one.
// triangle: the index of the triangle drawn (the surface map's; discarded unless asked for).
const char* kFragmentShader = R"(#version 450 core
in vec3 eye_normal;
uniform vec3 depth_from_window;  // perspective: (2 f n, f + n, f - n); orthographic: (0, n, f - n)
uniform bool ortho;
layout(location = 0) out vec4 result;
layout(location = 1) out int triangle;
void main() {
  triangle = gl_PrimitiveID;
  float zn = 2.0 * gl_FragCoord.z - 1.0;
  float depth = ortho ? depth_from_window.y + gl_FragCoord.z * depth_from_window.z
                      : depth_from_window.x / (depth_from_window.y - zn * depth_from_window.z);
  vec3 n = gl_FrontFacing ? eye_normal : -eye_normal;  // the inside of an open surface faces the viewer
  result = vec4(n, depth);
}
)";

}  // namespace

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  unsigned char dummy[4] = {};  // the context's own 1x1 framebuffer; we draw into an FBO
  Gl gl;
  std::string description;
  GLuint program = 0, vao = 0, positions = 0, normals = 0, indices = 0;
  GLuint fbo = 0, colour = 0, depth = 0, triangles = 0;
  GLint view_loc = -1, projection_loc = -1, depth_loc = -1, ortho_loc = -1;
  int fb_width = 0, fb_height = 0;
  bool triangles_attached = false;  // the triangle-index buffer has storage at the framebuffer's size
  std::size_t buffer_bytes[3] = {};  // sizes of the positions, normals and indices buffers
  std::vector<float> pixels;
  std::vector<int> triangle_pixels;
  GBuffer pool;  // the last result's buffers, reused once the caller has let go of them

  Impl() {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 4,
                           OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx) throw std::runtime_error("OSMesa: cannot create an OpenGL 4.5 core-profile context");
    try {
      const Current current(*this);
#define SS_GL_LOAD(name)                                                                        \
  gl.name = reinterpret_cast<decltype(gl.name)>(OSMesaGetProcAddress(#name));                   \
  if (!gl.name) throw std::runtime_error("OSMesa: no OpenGL entry point " #name);
      SS_GL_FUNCTIONS(SS_GL_LOAD)
#undef SS_GL_LOAD
      description = std::string(reinterpret_cast<const char*>(gl.glGetString(GL_RENDERER))) + "; " +
                    reinterpret_cast<const char*>(gl.glGetString(GL_VERSION));
      build_program();
      gl.glGenVertexArrays(1, &vao);
      gl.glGenBuffers(1, &positions);
      gl.glGenBuffers(1, &normals);
      gl.glGenBuffers(1, &indices);
      gl.glBindVertexArray(vao);
      gl.glBindBuffer(GL_ARRAY_BUFFER, positions);
      gl.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
      gl.glEnableVertexAttribArray(0);
      gl.glBindBuffer(GL_ARRAY_BUFFER, normals);
      gl.glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
      gl.glEnableVertexAttribArray(1);
      gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices);
      gl.glBindVertexArray(0);
      gl.glGenFramebuffers(1, &fbo);
      gl.glGenRenderbuffers(1, &colour);
      gl.glGenRenderbuffers(1, &depth);
      gl.glGenRenderbuffers(1, &triangles);
      check_gl("context setup");
      warm_up();
    } catch (...) {
      OSMesaDestroyContext(ctx);
      throw;
    }
  }

  // llvmpipe compiles a shader's machine code (LLVM) at its first draw with a given state, about
  // 28 ms of CPU: compiled here, with the context, by drawing one small triangle as a surface
  // map's render draws (the triangle index written too), so that a sequence's first frame does not
  // wait for it and a program can make its renderer beside its loading. Every render clears what it
  // draws into, so this draw leaves nothing behind but the buffers' sizes, which render() sets.
  void warm_up() {
    mesh::Mesh one;
    one.positions = {{-1.f, -1.f, 0.f}, {1.f, -1.f, 0.f}, {0.f, 1.f, 0.f}};
    one.normals.assign(3, Eigen::Vector3f(0.f, 0.f, 1.f));
    one.triangles = {{0, 1, 2}};
    one.report.closed = true;
    CameraOptions small;
    small.width = small.height = 4;
    draw(one, frame(one.bounding_sphere(), small), true);
  }

  ~Impl() {
    if (!ctx) return;
    if (OSMesaMakeCurrent(ctx, dummy, GL_UNSIGNED_BYTE, 1, 1)) {
      gl.glDeleteFramebuffers(1, &fbo);
      gl.glDeleteRenderbuffers(1, &colour);
      gl.glDeleteRenderbuffers(1, &depth);
      gl.glDeleteRenderbuffers(1, &triangles);
      gl.glDeleteBuffers(1, &positions);
      gl.glDeleteBuffers(1, &normals);
      gl.glDeleteBuffers(1, &indices);
      gl.glDeleteVertexArrays(1, &vao);
      gl.glDeleteProgram(program);
      OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    }
    OSMesaDestroyContext(ctx);
  }

  // The context is current on the calling thread only while this renderer works: left current, a
  // thread would still hold it when another thread takes the renderer (the studio's sessions move
  // between its pool's threads), and Mesa then flushes and switches it from two threads at once.
  class Current {
   public:
    explicit Current(Impl& r) {
      if (!OSMesaMakeCurrent(r.ctx, r.dummy, GL_UNSIGNED_BYTE, 1, 1)) {
        throw std::runtime_error("OSMesa: cannot make the context current");
      }
    }
    ~Current() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;
  };

  void check_gl(const char* where) {
    const GLenum e = gl.glGetError();
    if (e != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error ") + std::to_string(e) + " in " + where);
  }

  GLuint compile(GLenum type, const char* src) {
    const GLuint s = gl.glCreateShader(type);
    gl.glShaderSource(s, 1, &src, nullptr);
    gl.glCompileShader(s);
    GLint ok = 0;
    gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.glGetShaderInfoLog(s, sizeof log, nullptr, log);
      gl.glDeleteShader(s);
      throw std::runtime_error(std::string("OpenGL: shader does not compile: ") + log);
    }
    return s;
  }

  void build_program() {
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program = gl.glCreateProgram();
    gl.glAttachShader(program, vs);
    gl.glAttachShader(program, fs);
    gl.glLinkProgram(program);
    gl.glDeleteShader(vs);
    gl.glDeleteShader(fs);
    GLint ok = 0;
    gl.glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.glGetProgramInfoLog(program, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("OpenGL: program does not link: ") + log);
    }
    view_loc = gl.glGetUniformLocation(program, "view");
    projection_loc = gl.glGetUniformLocation(program, "projection");
    depth_loc = gl.glGetUniformLocation(program, "depth_from_window");
    ortho_loc = gl.glGetUniformLocation(program, "ortho");
  }

  void ensure_framebuffer(int w, int h, bool with_triangles) {
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    if (w != fb_width || h != fb_height) allocate_framebuffer(w, h);
    if (with_triangles && !triangles_attached) {
      gl.glBindRenderbuffer(GL_RENDERBUFFER, triangles);
      gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_R32I, w, h);
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, triangles);
      triangles_attached = true;
      check_complete(w, h);
    }
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl.glDrawBuffers(with_triangles ? 2 : 1, buffers);
  }

  void check_complete(int w, int h) {
    const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      fb_width = fb_height = 0;
      throw std::runtime_error("OpenGL: float framebuffer of " + std::to_string(w) + "x" + std::to_string(h) +
                               " is incomplete (status " + std::to_string(status) + ")");
    }
  }

  void allocate_framebuffer(int w, int h) {
    if (triangles_attached) {  // re-made at the new size when next asked for
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, 0);
      triangles_attached = false;
    }
    gl.glBindRenderbuffer(GL_RENDERBUFFER, colour);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, w, h);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, depth);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0};
    gl.glDrawBuffers(1, buffers);
    check_complete(w, h);
    fb_width = w;
    fb_height = h;
  }

  // Same size as last time: overwrite the storage instead of allocating new storage.
  void upload(GLenum target, GLuint buffer, int slot, const void* data, std::size_t bytes) {
    gl.glBindBuffer(target, buffer);
    if (bytes == buffer_bytes[slot]) {
      gl.glBufferSubData(target, 0, GLsizeiptr(bytes), data);
    } else {
      gl.glBufferData(target, GLsizeiptr(bytes), data, GL_DYNAMIC_DRAW);
      buffer_bytes[slot] = bytes;
    }
  }

  void draw(const mesh::Mesh& mesh, const Camera& cam, bool with_triangles) {
    const Current current(*this);
    ensure_framebuffer(cam.width, cam.height, with_triangles);
    gl.glViewport(0, 0, cam.width, cam.height);
    const float clear_colour[4] = {0, 0, 0, 0};
    const float clear_depth = 1;
    gl.glClearBufferfv(GL_COLOR, 0, clear_colour);
    gl.glClearBufferfv(GL_DEPTH, 0, &clear_depth);
    if (with_triangles) {
      const GLint none[4] = {-1, -1, -1, -1};
      gl.glClearBufferiv(GL_COLOR, 1, none);
    }
    gl.glEnable(GL_DEPTH_TEST);
    gl.glDepthFunc(GL_LESS);
    // A closed, outward-oriented mesh seen from outside shows front faces only; skipping the back
    // half halves llvmpipe's triangle setup. Open meshes show their inside through the holes.
    if (mesh.report.closed) gl.glEnable(GL_CULL_FACE);
    else gl.glDisable(GL_CULL_FACE);
    gl.glCullFace(GL_BACK);
    gl.glFrontFace(GL_CCW);
    gl.glDisable(GL_MULTISAMPLE);
    gl.glUseProgram(program);
    gl.glUniformMatrix4fv(view_loc, 1, GL_FALSE, cam.view.data());  // Eigen is column-major, as GL
    gl.glUniformMatrix4fv(projection_loc, 1, GL_FALSE, cam.projection.data());
    const double n = cam.near, f = cam.far;
    if (cam.ortho) gl.glUniform3f(depth_loc, 0.f, float(n), float(f - n));
    else gl.glUniform3f(depth_loc, float(2 * f * n), float(f + n), float(f - n));
    gl.glUniform1i(ortho_loc, cam.ortho ? 1 : 0);
    gl.glBindVertexArray(vao);
    upload(GL_ARRAY_BUFFER, positions, 0, mesh.positions.data(), mesh.positions.size() * sizeof(Eigen::Vector3f));
    upload(GL_ARRAY_BUFFER, normals, 1, mesh.normals.data(), mesh.normals.size() * sizeof(Eigen::Vector3f));
    upload(GL_ELEMENT_ARRAY_BUFFER, indices, 2, mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
    gl.glDrawElements(GL_TRIANGLES, GLsizei(3 * mesh.triangles.size()), GL_UNSIGNED_INT, nullptr);
    gl.glBindVertexArray(0);
    pixels.resize(std::size_t(cam.width) * cam.height * 4);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.glReadPixels(0, 0, cam.width, cam.height, GL_RGBA, GL_FLOAT, pixels.data());
    if (with_triangles) {
      triangle_pixels.resize(std::size_t(cam.width) * cam.height);
      gl.glReadBuffer(GL_COLOR_ATTACHMENT1);
      gl.glReadPixels(0, 0, cam.width, cam.height, GL_RED_INTEGER, GL_INT, triangle_pixels.data());
    }
    check_gl("render");
  }
};

void limit_renderer_threads(int rasterisers, bool shader_cache) {
  check_arg(rasterisers >= 0, "rasterisers", rasterisers, "0 (the calling thread draws) or more");
  ::setenv("LP_NUM_THREADS", std::to_string(rasterisers).c_str(), 0);  // 0: an existing value stays
  if (!shader_cache) ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

std::string Renderer::description() const { return impl_->description; }

GBuffer Renderer::render(const mesh::Mesh& mesh, const CameraOptions& options, int band) {
  options.check();
  check_arg(band >= 0 && band <= 256, "band", band, "0 to 256 px");
  mesh.check();  // indices in range: OpenGL would read past the arrays otherwise
  return draw_checked(mesh, frame(mesh.bounding_sphere(), options), band, nullptr);
}

GBuffer Renderer::render(const mesh::Mesh& mesh, const Camera& cam, int band) {
  check_camera(cam, band);
  mesh.check();
  return draw_checked(mesh, cam, band, nullptr);
}

GBuffer Renderer::render(const mesh::Mesh& mesh, const Camera& cam, int band, SurfaceMap& surface) {
  check_camera(cam, band);
  mesh.check();
  check_arg(mesh.triangles.size() <= std::size_t(std::numeric_limits<int>::max()), "mesh triangles",
            mesh.triangles.size(), "at most 2^31 - 1 for a surface map");
  return draw_checked(mesh, cam, band, &surface);
}

void Renderer::check_camera(const Camera& cam, int band) {
  check_arg(band >= 0 && band <= 256, "band", band, "0 to 256 px");
  check_arg(cam.width >= 1 && cam.width <= 8192 && cam.height >= 1 && cam.height <= 8192, "camera size",
            std::to_string(cam.width) + "x" + std::to_string(cam.height), "1 to 8192 px each way");
}

GBuffer Renderer::draw_checked(const mesh::Mesh& mesh, const Camera& cam, int band, SurfaceMap* surface) {
  impl_->draw(mesh, cam, surface != nullptr);

  const int W = cam.width, H = cam.height;
  GBuffer& gb = impl_->pool;
  ensure_exclusive(gb.normals, H, W, CV_32FC3);
  ensure_exclusive(gb.depth, H, W, CV_32FC1);
  ensure_exclusive(gb.mask, H, W, CV_8UC1);
  const float inf = std::numeric_limits<float>::infinity();
  for (int y = 0; y < H; ++y) {
    const float* src = impl_->pixels.data() + std::size_t(H - 1 - y) * W * 4;  // GL rows run bottom-up
    auto* n = gb.normals.ptr<cv::Vec3f>(y);
    auto* d = gb.depth.ptr<float>(y);
    auto* m = gb.mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; ++x, src += 4) {
      if (src[3] > 0) {
        const float len = std::sqrt(src[0] * src[0] + src[1] * src[1] + src[2] * src[2]);
        n[x] = len > 0 && std::isfinite(len) ? cv::Vec3f(src[0] / len, src[1] / len, src[2] / len) : cv::Vec3f(0, 0, 1);
        d[x] = src[3];
        m[x] = 255;
      } else {
        n[x] = cv::Vec3f(0, 0, 0);
        d[x] = inf;
        m[x] = 0;
      }
    }
  }
  compute_silhouette_band(gb, band);
  if (surface) detail::fill_surface_map(impl_->triangle_pixels, gb.mask, mesh, cam, *surface);
  return gb;  // a copy that shares the buffers; the pool reuses them only once this copy is gone
}

}  // namespace ss::render
