#include "cli.hpp"

#include "ss/apps/command_line.hpp"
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
  cli.input("--mesh", a.mesh, "MESH", "mesh file: .obj .off .ply .stl .om", true);
  cli.group("Mesh (how it is read and framed)");
  cli.fields(ss::mesh::load_fields(), a.load);
  cli.fields(ss::render::camera_fields(), a.camera, ss::render::kMeshGroup);
  cli.group("Camera");
  cli.fields(ss::render::camera_fields(), a.camera, ss::render::kCameraGroup);
  cli.group("Output");
  cli.output("--out", a.out, "NORMALS.png", "normal map (16-bit RGB, n * 0.5 + 0.5)", {".png"}, true);
  cli.output("--mask-out", a.mask_out, "MASK.png", "object mask (255 inside)", {".png", ".bmp"});
  cli.output("--depth", a.depth, "DEPTH.exr", "eye-space depth (float, +inf outside)", {".exr"});
  cli.output("--report", a.report, "REPORT.json", "the mesh's load report and the camera", {".json"});
  cli.number("--band", a.band, "silhouette band, px outside the object", {.min = 0, .max = 256}, "0 to 256 px");
  cli.retired("--normals", "--normals is now --vertex-normals here (the vertex-normal mode); --normals names an "
                           "input normal map in analogy_render");
  cli.retired("--mask", "--mask is now --mask-out here (the mask this writes); --mask names an input mask in "
                        "analogy_render and ss_imgdiff");
  return cli.parse<RenderGbufferArgs>(argc, argv, [&] {
    a.load.check();
    a.camera.check();
    return std::move(a);
  });
}

}  // namespace ss::apps
