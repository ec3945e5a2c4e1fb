#include "cli.hpp"

#include "ss/apps/command_line.hpp"
#include "ss/apps/motion_steps.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/mesh/load_fields.hpp"
#include "ss/render/camera_fields.hpp"

namespace ss::apps {

namespace {

AppInfo app_info() {
  AppInfo info;
  info.name = "render_gbuffer";
  info.summary = "Render a mesh's G-buffer (camera-space normals, mask, depth) to image files.";
  info.usage = "render_gbuffer --mesh MESH --out NORMALS.png [--mask-out MASK.png] [--depth DEPTH.exr] [flags]";
  info.exit_codes = {ss::exit_code::ok, ss::exit_code::failure, ss::exit_code::usage, ss::exit_code::bad_input,
                     ss::exit_code::interrupted};
  info.examples = {"render_gbuffer --mesh data/meshes/bunny.obj --out normals.png --mask-out mask.png",
                   "render_gbuffer --mesh model.stl --out n.png --weld --vertex-normals face --azimuth 30 --report r.json"};
  return info;
}

}  // namespace

ss::ParsedArgs<RenderGbufferArgs> parse_render_gbuffer_args(int argc, const char* const* argv) {
  RenderGbufferArgs a;
  a.band = ss::kDefaultBand;
  CommandLine cli(app_info());
  cli.group("Input");
  cli.input("--mesh", a.mesh, "MESH", "mesh file: .obj .off .ply .stl .om .gltf .glb .fbx .dae", true);
  cli.group("Mesh (how it is read and framed)");
  cli.fields(ss::mesh::load_fields(), a.load);
  cli.fields(ss::render::camera_fields(), a.camera, ss::render::kMeshGroup);
  cli.group("Camera");
  cli.fields(ss::render::camera_fields(), a.camera, ss::render::kCameraGroup);
  add_motion_step_flags(cli, a.azimuth_step, a.elevation_step);
  cli.group("Output");
  cli.output("--out", a.out, "NORMALS.png", "normal map (16-bit RGB, n * 0.5 + 0.5)", {".png"}, true);
  cli.output("--mask-out", a.mask_out, "MASK.png", "object mask (255 inside)", {".png", ".bmp"});
  cli.output("--depth", a.depth, "DEPTH.exr", "eye-space depth (float, +inf outside)", {".exr"});
  cli.output("--report", a.report, "REPORT.json", "the mesh's load report and the camera", {".json"});
  cli.output("--motion-next", a.motion_next, "NEXT.exr",
             "motion to the next frame (R, G = dx, dy px; B = 1 where disoccluded)", {".exr"});
  cli.output("--motion-prev", a.motion_prev, "PREV.exr", "motion to the previous frame, the same way", {".exr"});
  cli.number("--band", a.band, "silhouette band, px outside the object", {.min = 0, .max = 256}, "0 to 256 px");
  cli.retired("--normals", "--normals is now --vertex-normals here (the vertex-normal mode); --normals names an "
                           "input normal map in analogy_render");
  cli.retired("--mask", "--mask is now --mask-out here (the mask this writes); --mask names an input mask in "
                        "analogy_render and ss_imgdiff");
  return cli.parse<RenderGbufferArgs>(argc, argv, [&] {
    a.load.check();
    a.camera.check();
    check_motion_steps(a.elevation_step, a.camera.elevation);
    const bool motion = !a.motion_next.empty() || !a.motion_prev.empty();
    const bool steps = has_motion_steps(a.azimuth_step, a.elevation_step);
    if (motion && !steps) {
      throw ss::UsageError("--motion-next/--motion-prev: give --azimuth-step or --elevation-step (the neighbouring frames)");
    }
    if (!motion && steps) {
      throw ss::UsageError("--azimuth-step/--elevation-step: give --motion-next or --motion-prev (they only place the motion's frames)");
    }
    return std::move(a);
  });
}

}  // namespace ss::apps
