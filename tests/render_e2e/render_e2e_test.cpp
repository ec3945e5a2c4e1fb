// The bundled meshes render well with the default camera, and render_gbuffer's files read back
// through ss::load_gbuffer as the G-buffer the library made.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "ss/core/gbuffer.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"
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
  EXPECT_TRUE(std::filesystem::exists(dir.file("d.exr")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("r.json")));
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
