// The bundled meshes render well with the default camera, and render_gbuffer's files read back
// through ss::load_gbuffer as the G-buffer the library made.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ss/core/gbuffer.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/motion/motion.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/renderer.hpp"
#include "ss/core/image_io.hpp"
#include "ss/mesh/generate.hpp"
#include "ss_testing/gltf_writer.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss {
namespace {

const std::string kData = std::string(SS_SOURCE_DIR) + "/data/meshes/";

int run(const std::string& args) {
  const int status = std::system((std::string(RENDER_GBUFFER) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RenderE2E, BundledMeshesFillTheDefaultFrameWithRoomForTheBand) {
  render::Renderer r;
  for (const char* name : {"bunny.obj", "torus_knot.obj"}) {
    SCOPED_TRACE(name);
    const mesh::Mesh m = mesh::load(kData + name);
    EXPECT_TRUE(m.report.closed);
    const GBuffer gb = r.render(m);  // the demo's camera: 800x800, azimuth 0, elevation 0, fov 30
    ASSERT_NO_THROW(gb.check());
    const double fraction = cv::countNonZero(gb.mask) / (800.0 * 800.0);
    EXPECT_GT(fraction, 0.15);
    EXPECT_LT(fraction, 0.7);
    // Nothing within the band of the border, so every silhouette pixel has its full band.
    const cv::Rect inner(kDefaultBand + 1, kDefaultBand + 1, 800 - 2 * (kDefaultBand + 1), 800 - 2 * (kDefaultBand + 1));
    EXPECT_EQ(cv::countNonZero(gb.mask), cv::countNonZero(gb.mask(inner)));
    // Normals face the viewer on average, and the topmost object pixel's normal points up.
    double z = 0;
    int top = -1;
    for (int y = 0; y < 800 && top < 0; ++y)
      for (int x = 0; x < 800; ++x)
        if (gb.mask.at<uchar>(y, x)) {
          top = y;
          EXPECT_GT(gb.normals.at<cv::Vec3f>(y, x)[1], 0.5f);
          break;
        }
    for (int y = 0; y < 800; ++y)
      for (int x = 0; x < 800; ++x)
        if (gb.mask.at<uchar>(y, x)) z += gb.normals.at<cv::Vec3f>(y, x)[2];
    EXPECT_GT(z / cv::countNonZero(gb.mask), 0.5);
  }
}

TEST(RenderE2E, ToolFilesReadBackAsTheLibrarysGBuffer) {
  testing::TempDir dir;
  const std::string args = "--mesh " + kData + "torus_knot.obj --width 320 --height 240 --azimuth 20 --elevation 15 ";
  ASSERT_EQ(run(args + "--out " + dir.file("n.png") + " --mask-out " + dir.file("m.png") + " --depth " + dir.file("d.exr") +
                " --report " + dir.file("r.json")),
            0);
  const GBuffer files = load_gbuffer(dir.file("n.png"), dir.file("m.png"));
  render::CameraOptions o;
  o.width = 320;
  o.height = 240;
  o.azimuth = 20;
  o.elevation = 15;
  const GBuffer lib = render::Renderer().render(mesh::load(kData + "torus_knot.obj"), o);
  EXPECT_EQ(cv::norm(files.mask, lib.mask, cv::NORM_INF), 0);
  cv::Mat diff;
  cv::absdiff(files.normals, lib.normals, diff);
  EXPECT_LT(cv::norm(diff, cv::NORM_INF), 1e-4);  // 16-bit quantisation
  // Without the mask file, the non-zero pixels of the normal map give the same mask.
  EXPECT_EQ(cv::norm(load_gbuffer(dir.file("n.png")).mask, lib.mask, cv::NORM_INF), 0);
  // The depth EXR: each of its three channels the library's depth.
  const cv::Mat depth = cv::imread(dir.file("d.exr"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_32FC3);
  ASSERT_EQ(lib.depth.type(), CV_32FC1);
  std::vector<cv::Mat> ch;
  cv::split(depth, ch);
  for (const cv::Mat& c : ch) EXPECT_EQ(cv::norm(c, lib.depth, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(lib.depth, cv::NORM_INF), 0.0);
  // The report: the loaded mesh's own report, the camera as given, the object's pixel count.
  const mesh::Mesh m = mesh::load(kData + "torus_knot.obj");
  std::ifstream rf(dir.file("r.json"));
  const nlohmann::json r = nlohmann::json::parse(rf);
  EXPECT_EQ(r["mesh"]["source"], m.report.source);
  EXPECT_EQ(r["mesh"]["vertices"], m.report.vertices);
  EXPECT_EQ(r["mesh"]["faces"], m.report.faces);
  EXPECT_EQ(r["mesh"]["boundary_edges"], m.report.boundary_edges);
  EXPECT_EQ(r["mesh"]["nonmanifold_edges"], m.report.nonmanifold_edges);
  EXPECT_EQ(r["mesh"]["misoriented_edges"], m.report.misoriented_edges);
  EXPECT_EQ(r["mesh"]["degenerate_dropped"], m.report.degenerate_dropped);
  EXPECT_EQ(r["mesh"]["welded_vertices"], m.report.welded_vertices);
  EXPECT_EQ(r["mesh"]["triangulated_polygons"], m.report.triangulated_polygons);
  EXPECT_EQ(r["mesh"]["closed"], true);
  EXPECT_EQ(r["mesh"]["inverted_components_flipped"], m.report.inverted_components_flipped);
  EXPECT_GT(m.report.faces, 1000u);
  const nlohmann::json cam = {{"width", 320}, {"height", 240}, {"azimuth", 20.0}, {"elevation", 15.0},
                              {"fov", o.fov}, {"ortho", o.ortho}, {"roll", o.roll}, {"fill", o.fill}};
  EXPECT_EQ(r["camera"], cam);
  EXPECT_EQ(r["object_pixels"], cv::countNonZero(lib.mask));
  EXPECT_EQ(r["renderer"], render::Renderer().description());
}

TEST(RenderE2E, ToolWritesTheLibrarysMotion) {
  testing::TempDir dir;
  const std::string mesh = kData + "bunny.obj";
  ASSERT_EQ(run("--mesh " + mesh + " --width 200 --height 160 --ortho --azimuth 30 --azimuth-step 4 --out " + dir.file("n.png") +
                " --motion-next " + dir.file("next.exr") + " --motion-prev " + dir.file("prev.exr")),
            0);
  const mesh::Mesh m = mesh::load(mesh);
  render::CameraOptions o;
  o.width = 200;
  o.height = 160;
  o.ortho = true;
  o.azimuth = 30;
  render::Renderer r;
  render::SurfaceMap surface;
  const GBuffer gb = r.render(m, render::frame(m.bounding_sphere(), o), kDefaultBand, surface);
  EXPECT_EQ(cv::norm(load_gbuffer(dir.file("n.png")).mask, gb.mask, cv::NORM_INF), 0);
  const auto lib = render::motion_to_neighbours(r, surface, m, o, 4, 0);
  for (const auto& [name, field] : {std::pair<const char*, const motion::MotionField*>{"next.exr", &lib.next},
                                    {"prev.exr", &lib.previous}}) {
    const motion::MotionField file = motion::read_motion(dir.file(name));
    EXPECT_EQ(cv::norm(file.motion, field->motion, cv::NORM_INF), 0) << name;
    EXPECT_EQ(cv::norm(file.disocclusion, field->disocclusion, cv::NORM_INF), 0) << name;
  }
  // A turntable step moves the bunny's front one way and its back the other: both directions show.
  double lo, hi;
  cv::minMaxLoc(lib.next.motion.reshape(1, 0), &lo, &hi);
  EXPECT_LT(lo, -1);
  EXPECT_GT(hi, 1);
  // Motion outputs need a step, steps need an output, outputs are EXR, neighbours stay off the poles.
  const std::string base = "--mesh " + mesh + " --out " + dir.file("x.png");
  EXPECT_EQ(run(base + " --motion-next " + dir.file("x.exr")), 2);
  EXPECT_EQ(run(base + " --azimuth-step 2"), 2);
  EXPECT_EQ(run(base + " --azimuth-step 2 --motion-next " + dir.file("x.png.png")), 2);
  EXPECT_EQ(run(base + " --elevation 80 --elevation-step 11 --motion-prev " + dir.file("x.exr")), 2);
  EXPECT_EQ(run(base + " --azimuth-step 2 --motion-next " + dir.file("x.png")), 2);  // names --out's file
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.exr")));
}

TEST(RenderE2E, TheSameMeshAsObjGlbAndGltfRendersTheSameMask) {
  // A torus knot made here, written as OBJ (every float to round-trip), GLB and .gltf with a .bin,
  // through render_gbuffer.
  testing::TempDir dir;
  mesh::TorusKnotOptions o;
  o.segments = 200;
  o.sides = 16;
  const mesh::Mesh knot = mesh::build(mesh::torus_knot(o));
  testing::GltfMesh g;
  std::ostringstream obj;
  obj.precision(9);
  for (const auto& p : knot.positions) {
    g.positions.push_back({p.x(), p.y(), p.z()});
    obj << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  for (const auto& t : knot.triangles) {
    g.indices.insert(g.indices.end(), t.begin(), t.end());
    obj << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  testing::GltfScene scene;
  scene.meshes = {g};
  scene.nodes.resize(1);
  scene.nodes[0].mesh = 0;
  scene.roots = {0};
  dir.write("knot.obj", obj.str());
  dir.write("knot.glb", testing::glb_bytes(scene));
  testing::GltfFiles files = testing::gltf_files(scene);
  dir.write("knot.gltf", testing::gltf_text(files, "knot.bin"));
  dir.write("knot.bin", files.bin);
  const std::string camera = " --width 240 --height 200 --azimuth 35 --elevation 20";
  cv::Mat obj_mask, obj_normals;
  for (const std::string name : {"knot.obj", "knot.glb", "knot.gltf"}) {
    SCOPED_TRACE(name);
    ASSERT_EQ(run("--mesh " + dir.file(name) + camera + " --out " + dir.file(name + ".n.png") + " --mask-out " +
                  dir.file(name + ".m.png")),
              0);
    const cv::Mat mask = load_gray8(dir.file(name + ".m.png")), normals = load_rgb8(dir.file(name + ".n.png"));
    EXPECT_GT(cv::countNonZero(mask), 5000);
    if (obj_mask.empty()) {
      obj_mask = mask;
      obj_normals = normals;
      continue;
    }
    EXPECT_EQ(cv::norm(mask, obj_mask, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(normals, obj_normals, cv::NORM_INF), 0);
  }
}

TEST(RenderE2E, ToolExitCodesTellBadFlagsFromBadFiles) {
  testing::TempDir dir;
  EXPECT_EQ(run("--mesh " + kData + "bunny.obj --out " + dir.file("n.png") + " --elevation 120"), 2);
  EXPECT_EQ(run("--mesh " + kData + "bunny.obj --out " + dir.file("n.png") + " --vertex-normals smooth"), 2);
  EXPECT_EQ(run("--mesh " + kData + "bunny.obj --out " + dir.file("n.png") + " --normals face"), 2);  // renamed
  EXPECT_EQ(run("--mesh " + kData + "bunny.obj --out " + dir.file("n.png") + " --mask " + dir.file("m.png")), 2);
  EXPECT_EQ(run("--out " + dir.file("n.png")), 2);
  EXPECT_EQ(run("--mesh " + dir.file("missing.obj") + " --out " + dir.file("n.png")), 3);
  EXPECT_EQ(run("--mesh " + dir.write("bad.obj", "v 0 0 0\nv nan 1 0\nv 0 1 0\nf 1 2 3\n") + " --out " + dir.file("n.png")), 3);
  EXPECT_FALSE(std::filesystem::exists(dir.file("n.png")));
}

}  // namespace
}  // namespace ss
