// render_gbuffer: a mesh's G-buffer as files, to look at what the synthesis will be given.
//   render_gbuffer --mesh data/meshes/bunny.obj --out normals.png [--mask-out mask.png]
//                  [--depth depth.exr] [--report report.json] [camera flags] [mesh flags]
//                  [--motion-next next.exr] [--motion-prev prev.exr] --azimuth-step DEG [--elevation-step DEG]
// normals.png is 16-bit RGB = n * 0.5 + 0.5 (zero outside the object), the encoding
// ss::load_gbuffer reads back. The motion EXRs hold, for each pixel, the motion in px to the frame
// --azimuth-step degrees on (next) or back (previous) in R and G, and 1 in B where the pixel has no
// match there (ss::motion::write_motion). Exit codes (ss/core/exit_codes.hpp): 0 ok, 1 other failure, 2 bad or
// contradicting flags (outputs included, before any work), 3 bad input file, 5 interrupted. The
// command line is parsed by cli.cpp.
#include <cmath>
#include <csignal>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "ss/core/check.hpp"
#include "ss/core/fields_json.hpp"
#include "ss/core/exit_codes.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/image_io.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera_fields.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/renderer.hpp"

namespace {

extern "C" void on_signal(int) {
  // Async-signal-safe: unlink() over a fixed table, write(), _exit(). No output is left half-written.
  ss::remove_pending_temporaries_from_signal_handler();
  static const char msg[] = "render_gbuffer: interrupted\n";
  [[maybe_unused]] const auto n = ::write(ss::stderr_fd_for_signal_handler(), msg, sizeof msg - 1);
  ::_exit(ss::exit_code::interrupted);
}

int run(int argc, char** argv) {
  const auto parsed = ss::apps::parse_render_gbuffer_args(argc, argv);
  if (!parsed.options) return ss::finish_parse("render_gbuffer", parsed);
  const ss::apps::RenderGbufferArgs& a = *parsed.options;
  const std::string &mesh_path = a.mesh, &out = a.out, &mask_out = a.mask_out, &depth_out = a.depth,
                    &report_out = a.report;
  const ss::render::CameraOptions& cam = a.camera;
  const int band = a.band;
  const ss::mesh::LoadOptions& lo = a.load;

  const ss::mesh::Mesh mesh = ss::mesh::load(mesh_path, lo);
  ss::render::Renderer renderer;
  ss::GBuffer gb;
  std::optional<ss::render::NeighbourMotion> motion;
  if (a.motion_next.empty() && a.motion_prev.empty()) {
    gb = renderer.render(mesh, cam, band);
  } else {  // the same G-buffer, with the surface map the motion is computed from
    ss::render::SurfaceMap surface;
    gb = renderer.render(mesh, ss::render::frame(mesh.bounding_sphere(), cam), band, surface);
    motion = ss::render::motion_to_neighbours(renderer, surface, mesh, cam, a.azimuth_step, a.elevation_step);
  }
  ss::write_image(out, ss::encode_normals(gb, CV_16U));
  if (!mask_out.empty()) ss::write_image(mask_out, gb.mask);
  if (!depth_out.empty()) {
    cv::Mat d;
    cv::merge(std::vector<cv::Mat>{gb.depth, gb.depth, gb.depth}, d);  // EXR as RGB, each channel the depth
    ss::write_image(depth_out, d);
  }
  if (!a.motion_next.empty()) ss::motion::write_motion(a.motion_next, motion->next);
  if (!a.motion_prev.empty()) ss::motion::write_motion(a.motion_prev, motion->previous);
  const auto& r = mesh.report;
  if (!report_out.empty()) {
    nlohmann::json j = {
        {"mesh", {{"source", r.source}, {"vertices", r.vertices}, {"faces", r.faces}, {"boundary_edges", r.boundary_edges},
                  {"nonmanifold_edges", r.nonmanifold_edges}, {"misoriented_edges", r.misoriented_edges},
                  {"degenerate_dropped", r.degenerate_dropped}, {"welded_vertices", r.welded_vertices},
                  {"triangulated_polygons", r.triangulated_polygons}, {"closed", r.closed},
                  {"inverted_components_flipped", r.inverted_components_flipped}}},
        {"camera", ss::fields::to_json(ss::render::camera_fields(), cam)},
        {"object_pixels", cv::countNonZero(gb.mask)},
        {"renderer", renderer.description()}};
    if (motion) {
      j["motion"] = {{"azimuth_step", a.azimuth_step}, {"elevation_step", a.elevation_step},
                     {"disoccluded_pixels", {{"previous", cv::countNonZero(motion->previous.disocclusion)},
                                             {"next", cv::countNonZero(motion->next.disocclusion)}}}};
    }
    ss::write_file_atomic(report_out, j.dump(2) + "\n");
  }
  std::cout << r.summary() << "\n" << "wrote " << out << " (" << cv::countNonZero(gb.mask) << " object pixels)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return ss::run_app("render_gbuffer", [&] { return run(argc, argv); });
}
