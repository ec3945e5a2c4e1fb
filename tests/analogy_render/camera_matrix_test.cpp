// analogy_render --camera-matrix: the camera as matrices (ss/render/camera_matrices.hpp). A framed
// camera handed over as its matrices draws the flag render's bytes; a shifted one draws what the
// library draws with it; contradicting flags and bad files are refused.
#include <gtest/gtest.h>

#if SS_APP_HAS_MESH
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include <opencv2/imgproc.hpp>

#include "inputs.hpp"
#include "ss/core/core.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera_matrices.hpp"
#include "ss/render/renderer.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/synth.hpp"
#include "ss_testing/temp_dir.hpp"

namespace {

using namespace ss::testing::analogy_render;
using ss::testing::TempDir;

TEST(AnalogyRenderCameraMatrix, AFramedCameraAsMatricesDrawsTheFlagRendersBytes) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string obj = dir.write("ball.obj", icosphere_obj(1.0, 0.7, 0.5));
  const std::string flags = "--width 96 --height 64 --azimuth 30 --elevation 10 --fov 40 --fill 0.8 --roll 12";
  ss::render::CameraOptions cam;
  cam.width = 96;
  cam.height = 64;
  cam.azimuth = 30;
  cam.elevation = 10;
  cam.fov = 40;
  cam.fill = 0.8;
  cam.roll = 12;
  for (const bool ortho : {false, true}) {
    SCOPED_TRACE(ortho ? "ortho" : "perspective");
    cam.ortho = ortho;
    const std::string json = dir.file(ortho ? "ortho.json" : "perspective.json");
    ss::render::write_camera_matrices(json, ss::render::matrices_of(ss::render::frame(ss::mesh::load(obj).bounding_sphere(), cam)));
    const std::string common = "--style " + in.atlas + " --mesh " + obj + " ";
    ASSERT_EQ(run(dir, common + flags + (ortho ? " --ortho" : "") + " --out " + dir.file("flags.png")).code, 0);
    const Outcome r = run(dir, common + "--camera-matrix " + json + " --out " + dir.file("matrix.png") + " --stats " +
                                   dir.file("matrix_stats.json") + " --dump " + dir.file("d"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(dir.file("flags.png")), slurp(dir.file("matrix.png")));
    std::ifstream sf(dir.file("matrix_stats.json"));
    const nlohmann::json stats = nlohmann::json::parse(sf);
    EXPECT_EQ(stats["parameters"]["camera"]["camera_matrix"], json);
    EXPECT_GT(ss::load_gray8(dir.file("d/mask.png")).size().area(), 0);
  }
}

TEST(AnalogyRenderCameraMatrix, AShiftedCameraDrawsWhatTheLibraryDrawsWithIt) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string obj = dir.write("ball.obj", icosphere_obj());
  // A perspective camera 4 units up the z axis, looking down -z, with the view axis 20 px right and
  // 10 px up of the image's centre.
  ss::render::CameraMatrices m;
  m.width = 80;
  m.height = 60;
  m.view(2, 3) = -4;
  const double focal = 70, n = 0.5, f = 10;
  m.projection << focal / 40, 0, -20 / 40.0, 0, 0, focal / 30, -10 / 30.0, 0, 0, 0, -(f + n) / (f - n), -2 * f * n / (f - n),
      0, 0, -1, 0;
  const std::string json = dir.file("camera.json");
  ss::render::write_camera_matrices(json, m);
  const Outcome r = run(dir, "--style " + in.atlas + " --mesh " + obj + " --camera-matrix " + json + " --out " + dir.file("m.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  const ss::render::Camera camera = ss::render::camera_from_matrices(m);
  EXPECT_NEAR(camera.shift.x(), 20, 1e-9);
  EXPECT_NEAR(camera.shift.y(), -10, 1e-9);
  const ss::GBuffer gb = ss::render::Renderer().render(ss::mesh::load(obj), camera, ss::synth::Options{}.band);
  const ss::StyleAtlas atlas = ss::load_atlas(in.atlas);
  const ss::synth::Result lib = ss::synth::synthesize(atlas, gb, ss::synth::Options{});
  // On analogy_render's default background, the drawing's paper seeded as the synthesis.
  const cv::Mat drawn = ss::synth::compose(lib, gb.mask, atlas, ss::synth::Background{});
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("m.png")), drawn, cv::NORM_INF), 0);
  // The ball's centre, on the view axis, is drawn there: (39.5 + 20, 29.5 - 10).
  cv::Moments mo = cv::moments(gb.mask, true);
  EXPECT_NEAR(mo.m10 / mo.m00, 59.5, 0.5);
  EXPECT_NEAR(mo.m01 / mo.m00, 19.5, 0.5);
}

TEST(AnalogyRenderCameraMatrix, ContradictionsAndBadFilesAreRefused) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string obj = dir.write("ball.obj", icosphere_obj());
  ss::render::CameraOptions cam;
  cam.width = 40;
  cam.height = 30;
  ss::render::CameraMatrices good = ss::render::matrices_of(ss::render::frame(ss::mesh::load(obj).bounding_sphere(), cam));
  const std::string json = dir.file("camera.json");
  ss::render::write_camera_matrices(json, good);
  const std::string common = "--style " + in.atlas + " --out " + dir.file("x.png") + " ";
  const auto refused = [&](const std::string& args, int code, const std::string& words) {
    const Outcome r = run(dir, common + args);
    EXPECT_EQ(r.code, code) << args << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  };
  refused("--mesh " + obj + " --camera-matrix " + json + " --width 50", 2, "--width: --camera-matrix gives the whole camera");
  refused("--mesh " + obj + " --camera-matrix " + json + " --fill 0.5", 2, "--fill");
  refused("--mesh " + obj + " --camera-matrix " + json + " --azimuth 0,90", 2, "--azimuth");
  refused("--mesh " + obj + " --camera-matrix " + json + " --dump " + dir.file("d") + " --azimuth-step 2", 2, "--azimuth-step");
  refused("--normals " + in.normals + " --camera-matrix " + json, 2, "--camera-matrix is the camera of a --mesh render");
  refused("--mesh " + obj + " --camera-matrix " + dir.file("missing.json"), 3, "missing.json");
  ss::render::CameraMatrices scaled = good;
  scaled.view.topLeftCorner<3, 3>() *= 2;
  ss::render::write_camera_matrices(dir.file("scaled.json"), scaled);
  refused("--mesh " + obj + " --camera-matrix " + dir.file("scaled.json"), 3, "camera matrices '" + dir.file("scaled.json") + "': view rotation");
  refused("--mesh " + obj + " --camera-matrix " + dir.write("junk.json", "{\"width\": 4}"), 3, "junk.json");
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

}  // namespace
#endif
