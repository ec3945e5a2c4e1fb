// render_gbuffer: a mesh's G-buffer as files, to look at what the synthesis will be given.
//   render_gbuffer --mesh data/meshes/bunny.obj --out normals.png [--mask mask.png] [--depth depth.exr]
//                  [--report report.json] [camera flags] [mesh flags]
// normals.png is 16-bit RGB = n * 0.5 + 0.5 (zero outside the object), the encoding
// ss::load_gbuffer reads back. Exit codes: 0 ok, 1 other failure, 2 bad flags, 3 bad input file.
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/image_io.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

int run(int argc, char** argv) {
  CLI::App app{"Renders a mesh's G-buffer (camera-space normals, mask, depth) to image files"};
  std::string mesh_path, out, mask_out, depth_out, report_out, normals_mode = "angle";
  int band = ss::kDefaultBand;
  ss::mesh::LoadOptions lo;
  ss::render::CameraOptions cam;
  app.add_option("--mesh", mesh_path, "mesh file: .obj .off .ply .stl .om")->required();
  app.add_option("--out", out, "normal map PNG (16-bit, n * 0.5 + 0.5)")->required();
  app.add_option("--mask", mask_out, "mask PNG (255 inside)");
  app.add_option("--depth", depth_out, "eye-space depth EXR (float, +inf outside)");
  app.add_option("--report", report_out, "JSON with the mesh report and the camera");
  app.add_option("--band", band, "silhouette band, px")->capture_default_str();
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  try {
    lo.normals = ss::mesh::parse_normal_mode(normals_mode);
    lo.check();
    cam.check();
    ss::check_arg(band >= 0 && band <= 256, "band", band, "0 to 256 px");
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  const ss::mesh::Mesh mesh = ss::mesh::load(mesh_path, lo);
  ss::render::Renderer renderer;
  const ss::GBuffer gb = renderer.render(mesh, cam, band);
  ss::write_image(out, ss::encode_normals(gb, CV_16U));
  if (!mask_out.empty()) ss::write_image(mask_out, gb.mask);
  if (!depth_out.empty()) {
    cv::Mat d;
    cv::merge(std::vector<cv::Mat>{gb.depth, gb.depth, gb.depth}, d);  // EXR as RGB, each channel the depth
    ss::write_image(depth_out, d);
  }
  const auto& r = mesh.report;
  if (!report_out.empty()) {
    const nlohmann::json j = {
        {"mesh", {{"source", r.source}, {"vertices", r.vertices}, {"faces", r.faces}, {"boundary_edges", r.boundary_edges},
                  {"nonmanifold_edges", r.nonmanifold_edges}, {"misoriented_edges", r.misoriented_edges},
                  {"degenerate_dropped", r.degenerate_dropped}, {"welded_vertices", r.welded_vertices},
                  {"triangulated_polygons", r.triangulated_polygons}, {"closed", r.closed},
                  {"inverted_components_flipped", r.inverted_components_flipped}}},
        {"camera", {{"width", cam.width}, {"height", cam.height}, {"azimuth", cam.azimuth}, {"elevation", cam.elevation},
                    {"fov", cam.fov}, {"ortho", cam.ortho}, {"fill", cam.fill}}},
        {"object_pixels", cv::countNonZero(gb.mask)},
        {"renderer", renderer.description()}};
    ss::write_file_atomic(report_out, j.dump(2) + "\n");
  }
  std::cout << r.summary() << "\n" << "wrote " << out << " (" << cv::countNonZero(gb.mask) << " object pixels)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "render_gbuffer: " << e.what() << "\n";
    return 2;
  } catch (const ss::InputError& e) {
    std::cerr << "render_gbuffer: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "render_gbuffer: " << e.what() << "\n";
    return 1;
  }
}
