#include "cli.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include <CLI/CLI.hpp>

#include "ss/apps/command_line.hpp"
#include "ss/apps/motion_steps.hpp"

#include "ss/core/gbuffer.hpp"

namespace ss::apps {

ss::ParsedArgs<RenderGbufferArgs> parse_render_gbuffer_args(int argc, const char* const* argv) {
  RenderGbufferArgs a;
  a.band = ss::kDefaultBand;
  CLI::App app{"Renders a mesh's G-buffer (camera-space normals, mask, depth) to image files"};
  app.footer(ss::kExitCodesHelp);
  std::string normals_mode = "angle";
  ss::mesh::LoadOptions& lo = a.load;
  ss::render::CameraOptions& cam = a.camera;
  app.add_option("--mesh", a.mesh, "mesh file: .obj .off .ply .stl .om .gltf .glb .fbx .dae")->required();
  app.add_option("--out", a.out, "normal map PNG (16-bit, n * 0.5 + 0.5)")->required();
  app.add_option("--mask", a.mask, "mask PNG (255 inside)");
  app.add_option("--depth", a.depth, "eye-space depth EXR (float, +inf outside)");
  app.add_option("--report", a.report, "JSON with the mesh report and the camera");
  app.add_option("--motion-next", a.motion_next, "EXR: motion to the next frame (R, G = dx, dy px; B = 1 disoccluded)");
  app.add_option("--motion-prev", a.motion_prev, "EXR: motion to the previous frame, the same way");
  ss::apps::add_motion_step_flags(app, a.azimuth_step, a.elevation_step);
  app.add_option("--band", a.band, "silhouette band, px")->capture_default_str();
  app.add_option("--width", cam.width, "image width, px")->capture_default_str();
  app.add_option("--height", cam.height, "image height, px")->capture_default_str();
  app.add_option("--azimuth", cam.azimuth, "camera azimuth about the y axis, degrees")->capture_default_str();
  app.add_option("--elevation", cam.elevation, "camera elevation, degrees")->capture_default_str();
  app.add_option("--fov", cam.fov, "perspective field of view across the smaller side, degrees")->capture_default_str();
  app.add_flag("--ortho", cam.ortho, "orthographic camera");
  app.add_option("--fill", cam.fill, "bounding sphere radius / half the smaller side")->capture_default_str();
  app.add_flag("--weld", lo.weld, "merge vertices a file splits");
  app.add_option("--weld_tolerance,--weld-tolerance", lo.weld_tolerance, "fraction of the bounding-box diagonal")->capture_default_str();
  app.add_option("--normals", normals_mode, "vertex normals: angle, area or face")->capture_default_str();
  app.add_option("--crease_angle_deg,--crease-angle-deg", lo.crease_angle_deg, "split normals where faces meet at more than this")
      ->capture_default_str();
  return ss::apps::parse_command_line<RenderGbufferArgs>(app, argc, argv, [&] {
    // CLI11 takes "" as given: refuse empty paths for the required flags (as the fuzz target checks).
    if (a.mesh.empty()) throw ss::UsageError("--mesh: an empty path");
    if (a.out.empty()) throw ss::UsageError("--out: an empty path");
    lo.normals = ss::mesh::parse_normal_mode(normals_mode);
    lo.check();
    cam.check();
    ss::check_arg(a.band >= 0 && a.band <= 256, "band", a.band, "0 to 256 px");
    ss::apps::check_motion_steps(a.azimuth_step, a.elevation_step, cam.elevation);
    const bool motion = !a.motion_next.empty() || !a.motion_prev.empty();
    const bool steps = a.azimuth_step != 0 || a.elevation_step != 0;
    if (motion && !steps) {
      throw ss::UsageError("--motion-next/--motion-prev: give --azimuth-step or --elevation-step (the neighbouring frames)");
    }
    if (!motion && steps) {
      throw ss::UsageError("--azimuth-step/--elevation-step: give --motion-next or --motion-prev (they only place the motion's frames)");
    }
    for (const auto& [flag, path] : {std::pair<const char*, const std::string*>{"--motion-next", &a.motion_next},
                                     {"--motion-prev", &a.motion_prev}}) {
      const std::string ext = std::filesystem::path(*path).extension().string();
      if (!path->empty() && ext != ".exr" && ext != ".EXR") {
        throw ss::UsageError(std::string(flag) + " '" + *path + "': expected a .exr file");
      }
    }
    // Two outputs naming one file would overwrite each other; the input is never an output.
    std::set<std::string> seen{a.mesh};
    for (const auto& [flag, path] : {std::pair<const char*, const std::string*>{"--out", &a.out}, {"--mask", &a.mask},
                                     {"--depth", &a.depth}, {"--report", &a.report},
                                     {"--motion-next", &a.motion_next}, {"--motion-prev", &a.motion_prev}}) {
      if (path->empty()) continue;
      if (!seen.insert(*path).second) throw ss::UsageError(std::string(flag) + " '" + *path + "': names a file already named by another flag");
    }
    return std::move(a);
  });
}

}  // namespace ss::apps
