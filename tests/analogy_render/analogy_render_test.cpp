#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/core.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/synth.hpp"
#include "inputs.hpp"
#if SS_APP_HAS_MESH
#include "ss/mesh/mesh.hpp"
#include "ss/render/motion.hpp"
#include "ss/render/renderer.hpp"
#endif
#include "ss_testing/temp_dir.hpp"

namespace {

using namespace ss::testing::analogy_render;
using ss::testing::TempDir;

TEST(AnalogyRender, RendersNormalsLikeTheLibraryAndWritesStatsAndDump) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const Outcome r = run(dir, "--style " + in.atlas + " --normals " + in.normals + " --mask " + in.mask + " --out " +
                             dir.file("out.png") + " --stats " + dir.file("stats.json") + " --dump " + dir.file("dump"));
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat out = ss::load_rgb8(dir.file("out.png"));
  const ss::synth::Result lib = ss::synth::synthesize(ss::load_atlas(in.atlas), in.gb, ss::synth::Options{});
  EXPECT_EQ(cv::norm(out, written(lib, in.gb, ss::load_atlas(in.atlas)), cv::NORM_INF), 0);

  std::ifstream sf(dir.file("stats.json"));
  const nlohmann::json s = nlohmann::json::parse(sf);
  // The stages are disjoint spans of the run, so the whole run is at least their sum.
  double stages = 0;
  for (const char* k : {"load", "render", "init", "synthesis", "silhouette", "write"}) {
    ASSERT_TRUE(s["timings_ms"].contains(k)) << k;
    stages += s["timings_ms"][k].get<double>();
  }
  EXPECT_GE(s["timings_ms"]["total"].get<double>(), stages * (1 - 1e-12)) << s["timings_ms"].dump();
  EXPECT_GT(s["timings_ms"]["synthesis"].get<double>(), 0.0);
  EXPECT_EQ(s["pixels"]["object"].get<std::int64_t>(), lib.object_pixels);
  EXPECT_EQ(s["pixels"]["band"].get<std::int64_t>(), lib.band_pixels);
  EXPECT_EQ(s["parameters"]["window"], 3);
  EXPECT_EQ(s["parameters"]["search"], "coherent");  // the default mode
  EXPECT_EQ(s["parameters"]["preset"], "coherent");
  EXPECT_EQ(s["parameters"]["coherent"]["tone_weight"], ss::synth::Options{}.tone_weight);
  EXPECT_EQ(s["seed"], 0);

  const cv::Mat src = cv::imread(dir.file("dump/source.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(src.type(), CV_16UC3);  // BGR as OpenCV reads it: [0] = valid flag, [1] = y, [2] = x
  int mismatches = 0;
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) {
      const cv::Vec3w v = src.at<cv::Vec3w>(y, x);
      const cv::Vec2i s2 = lib.source.at<cv::Vec2i>(y, x);
      mismatches += s2[0] < 0 ? v != cv::Vec3w(0, 0, 0) : v != cv::Vec3w(65535, ushort(s2[1]), ushort(s2[0]));
    }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("dump/envmap.png")), lib.initial, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(ss::load_gray8(dir.file("dump/mask.png")), in.gb.mask, cv::NORM_INF), 0);
  const ss::GBuffer again = ss::load_gbuffer(dir.file("dump/normals.png"), dir.file("dump/mask.png"));
  EXPECT_LT(cv::norm(again.normals, in.gb.normals, cv::NORM_INF), 1e-4);
  EXPECT_EQ(ss::testing::count_temporaries(dir.path()), 0);
}

TEST(AnalogyRender, PresetPaperIsThePapersSettingsAndFlagsOverrideIt) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string base = "--style " + in.atlas + " --normals " + in.normals + " --mask " + in.mask;
  const ss::StyleAtlas atlas = ss::load_atlas(in.atlas);
  ASSERT_EQ(run(dir, base + " --preset paper --out " + dir.file("p.png") + " --stats " + dir.file("p.json")).code, 0);
  const ss::synth::Result paper = ss::synth::synthesize(atlas, in.gb, ss::synth::preset("paper"));
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("p.png")), written(paper, in.gb, atlas), cv::NORM_INF), 0);
  std::ifstream sf(dir.file("p.json"));
  const nlohmann::json s = nlohmann::json::parse(sf);
  EXPECT_EQ(s["parameters"]["search"], "targeted");
  EXPECT_EQ(s["parameters"]["window"], 5);
  EXPECT_EQ(s["parameters"]["preset"], "paper");
  // An explicit flag overrides the preset, before or after it.
  ss::synth::Options w3 = ss::synth::preset("paper");
  w3.window = 3;
  const cv::Mat lib3 = written(ss::synth::synthesize(atlas, in.gb, w3), in.gb, atlas);
  ASSERT_EQ(run(dir, base + " --preset paper --window 3 --out " + dir.file("a.png")).code, 0);
  ASSERT_EQ(run(dir, base + " --window 3 --preset=paper --out " + dir.file("b.png")).code, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("a.png")), lib3, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("b.png")), lib3, cv::NORM_INF), 0);
  ASSERT_EQ(run(dir, base + " --preset coherent --out " + dir.file("c.png")).code, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("c.png")), written(ss::synth::synthesize(atlas, in.gb, ss::synth::Options{}), in.gb, atlas),
                     cv::NORM_INF),
            0);
  const Outcome bad = run(dir, base + " --preset fast --out " + dir.file("x.png"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--preset = 'fast': expected paper | coherent"), std::string::npos) << bad.err;
  // The coherent sweep refuses the paper-only settings it would ignore, naming the preset that has them.
  const Outcome order = run(dir, base + " --order random --out " + dir.file("x.png"));
  EXPECT_EQ(order.code, 2);
  EXPECT_NE(order.err.find("preset paper"), std::string::npos) << order.err;
}

TEST(AnalogyRender, SameBytesAtAnyThreadCountAndFlagsChangeTheOutput) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string coherent = "--style " + in.atlas + " --normals " + in.normals + " --mask " + in.mask;
  ASSERT_EQ(run(dir, coherent + " --out " + dir.file("c1.png") + " --threads 1").code, 0);
  ASSERT_EQ(run(dir, coherent + " --out " + dir.file("c2.png") + " --threads 2").code, 0);
  const cv::Mat c1 = ss::load_rgb8(dir.file("c1.png"));
  EXPECT_EQ(cv::norm(c1, ss::load_rgb8(dir.file("c2.png")), cv::NORM_INF), 0);
  for (const char* flag : {"--window 5", "--tone_weight 3", "--tone_sigma 2", "--coherence off", "--coherence_factor 0.5",
                           "--tone_feedback 3", "--tone_shift 1", "--shift_speed 0.2", "--tone_inset 0.9",
                           "--tone_balance 0", "--rim_anchor 0", "--band_guide 0", "--passes 2", "--patch 3"}) {
    const Outcome r = run(dir, coherent + " --out " + dir.file("f.png") + " " + flag);
    ASSERT_EQ(r.code, 0) << flag << ": " << r.err;
    EXPECT_GT(cv::norm(c1, ss::load_rgb8(dir.file("f.png")), cv::NORM_L1), 0) << flag;
  }
  const std::string base = coherent + " --preset paper";
  ASSERT_EQ(run(dir, base + " --out " + dir.file("t1.png") + " --threads 1").code, 0);
  ASSERT_EQ(run(dir, base + " --out " + dir.file("t2.png") + " --threads 2").code, 0);
  const cv::Mat t1 = ss::load_rgb8(dir.file("t1.png"));
  EXPECT_EQ(cv::norm(t1, ss::load_rgb8(dir.file("t2.png")), cv::NORM_INF), 0);
  for (const char* flag : {"--search envmap", "--window 3", "--patch 3", "--weighting uniform", "--sigma 2",
                           "--feature rgb", "--order random", "--order interval", "--passes 2", "--silhouette off",
                           "--band 4", "--inset 0.9", "--init noise"}) {
    const Outcome r = run(dir, base + " --out " + dir.file("f.png") + " " + flag);
    ASSERT_EQ(r.code, 0) << flag << ": " << r.err;
    EXPECT_GT(cv::norm(t1, ss::load_rgb8(dir.file("f.png")), cv::NORM_L1), 0) << flag;
  }
}

TEST(AnalogyRender, PlainImageStyleWithDiscAndBackgrounds) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string base = "--style " + in.image + " --disc 40,40,30 --normals " + in.normals + " --mask " + in.mask;
  ASSERT_EQ(run(dir, base + " --out " + dir.file("a.png")).code, 0);
  const ss::StyleAtlas atlas = ss::StyleAtlas::from_image(ss::load_rgb8(in.image), 40, 40, 30, 16);
  const ss::synth::Result lib = ss::synth::synthesize(atlas, in.gb, ss::synth::Options{});
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("a.png")), written(lib, in.gb, atlas), cv::NORM_INF), 0);
  const auto composed = [&](const std::string& spelling, int bits = 8) {
    ss::synth::Background b = ss::synth::parse_background(spelling);
    b.bit_depth = bits;
    return ss::synth::compose(lib, in.gb.mask, atlas, b);
  };

  // Transparent: the library's soft alpha, 1 on the object and 0 beyond the band.
  ASSERT_EQ(run(dir, base + " --out " + dir.file("t.png") + " --background transparent").code, 0);
  const cv::Mat t = cv::imread(dir.file("t.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(t.type(), CV_8UC4);
  cv::Mat rgba;
  cv::cvtColor(t, rgba, cv::COLOR_BGRA2RGBA);
  EXPECT_EQ(cv::norm(rgba, composed("transparent"), cv::NORM_INF), 0);
  std::vector<cv::Mat> ch;
  cv::split(rgba, ch);
  EXPECT_EQ(cv::countNonZero(ch[3] & ~lib.coverage), 0);
  EXPECT_EQ(cv::countNonZero((ch[3] != 255) & in.gb.mask), 0);
  EXPECT_GT(cv::countNonZero((ch[3] > 0) & (ch[3] < 255)), 0);  // soft in the band

  // Colours in the new spelling and the two older ones.
  ASSERT_EQ(run(dir, base + " --out " + dir.file("c.png") + " --background 10,20,30").code, 0);
  const cv::Mat c = ss::load_rgb8(dir.file("c.png"));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(c.at<cv::Vec3b>(35, 45), lib.rgb.at<cv::Vec3b>(35, 45));
  EXPECT_EQ(cv::norm(c, composed("color:#0a141e"), cv::NORM_INF), 0);
  for (const char* spelling : {"'#0a141e'", "color:#0a141e"}) {
    ASSERT_EQ(run(dir, base + " --out " + dir.file("h.png") + " --background " + spelling).code, 0);
    EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("h.png")), c, cv::NORM_INF), 0) << spelling;
  }
  ASSERT_EQ(run(dir, base + " --out " + dir.file("f.png") + " --background paper-flat").code, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("f.png")), composed("paper-flat"), cv::NORM_INF), 0);

  // 16 bits per channel.
  ASSERT_EQ(run(dir, base + " --out " + dir.file("d.png") + " --background transparent --bit-depth 16").code, 0);
  const cv::Mat d = cv::imread(dir.file("d.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(d.type(), CV_16UC4);
  cv::cvtColor(d, rgba, cv::COLOR_BGRA2RGBA);
  EXPECT_EQ(cv::norm(rgba, composed("transparent", 16), cv::NORM_INF), 0);
}

TEST(AnalogyRender, ExitCodesAndOneLineErrors) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string base = "--style " + in.atlas + " --normals " + in.normals + " --mask " + in.mask;
  const std::string out = " --out " + dir.file("x.png");
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  const Case cases[] = {
      {base + out + " --window 4", 2, "window = 4"},
      {base + out + " --silhouette maybe", 2, "--silhouette"},
      {base + out + " --search flann", 2, "--search = 'flann'"},
      {base + out + " --band -1", 2, "band = -1"},
      {base + out + " --window 999", 2, "window"},
      {base + out + " --background purple", 2, "--background"},
      {base + " --out " + dir.file("x.jpg") + " --background transparent", 2, "JPEG"},
      {base + " --out " + dir.file("x.jpg") + " --bit-depth 16", 2, "--bit-depth 16"},
      {base + out + " --bit-depth 12", 2, "--bit-depth"},
      {base + " --nonsense 1" + out, 2, ""},
      {base, 2, "--out"},
      {"--style " + in.atlas + out, 2, "--mesh or --normals"},
      {"--style " + dir.file("missing.json") + " --normals " + in.normals + out, 3, "missing.json"},
      {"--style " + in.atlas + " --normals " + dir.write("bad.png", "\x89PNG\r\n\x1a\nxx") + out, 3, "bad.png"},
      {"--style " + in.atlas + " --normals " + in.normals + " --mask " + dir.file("nomask.png") + out, 3, "nomask.png"},
      {"--style " + in.atlas + " --disc 1,2,3 --normals " + in.normals + out, 2, "--disc"},
      {"--style " + in.image + " --disc 1,2 --normals " + in.normals + out, 2, "--disc"},
  };
  for (const Case& c : cases) {
    const Outcome r = run(dir, c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("analogy_render: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
  EXPECT_EQ(ss::testing::count_temporaries(dir.path()), 0);
}

#if SS_APP_HAS_MESH
TEST(AnalogyRender, RendersAMesh) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string obj = dir.write("ball.obj", icosphere_obj());
  const Outcome r = run(dir, "--style " + in.atlas + " --mesh " + obj + " --width 96 --height 64 --out " +
                                 dir.file("m.png") + " --stats " + dir.file("m.json") + " --dump " + dir.file("d"));
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat out = ss::load_rgb8(dir.file("m.png"));
  EXPECT_EQ(out.size(), cv::Size(96, 64));
  // The library's render and synthesis on the same camera give the same bytes.
  ss::render::CameraOptions cam;
  cam.width = 96;
  cam.height = 64;
  const ss::GBuffer gb = ss::render::Renderer().render(ss::mesh::load(obj), cam, ss::synth::Options{}.band);
  const ss::synth::Result lib = ss::synth::synthesize(ss::load_atlas(in.atlas), gb, ss::synth::Options{});
  EXPECT_EQ(cv::norm(out, written(lib, gb, ss::load_atlas(in.atlas)), cv::NORM_INF), 0);
  std::ifstream sf(dir.file("m.json"));
  const nlohmann::json s = nlohmann::json::parse(sf);
  EXPECT_EQ(s["pixels"]["object"].get<std::int64_t>(), lib.object_pixels);
  EXPECT_GT(lib.object_pixels, 1000);  // a ball filling 90% of the short side
  EXPECT_EQ(s["pixels"]["band"].get<std::int64_t>(), lib.band_pixels);
  EXPECT_GT(s["timings_ms"]["render"].get<double>(), 0.0);
  // The dump holds that G-buffer (normals to 16-bit quantisation).
  const ss::GBuffer dumped = ss::load_gbuffer(dir.file("d/normals.png"), dir.file("d/mask.png"));
  EXPECT_EQ(cv::norm(dumped.mask, gb.mask, cv::NORM_INF), 0);
  EXPECT_LT(cv::norm(dumped.normals, gb.normals, cv::NORM_INF), 1e-4);
}

TEST(AnalogyRender, DumpWritesTheMotionToTheNeighbouringFrames) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string obj = dir.write("ball.obj", icosphere_obj());
  const std::string common = "--style " + in.atlas + " --mesh " + obj + " --width 96 --height 64 --azimuth 10 --elevation 5 ";
  const Outcome r = run(dir, common + "--out " + dir.file("m.png") + " --dump " + dir.file("d") +
                                 " --azimuth-step 3 --elevation-step -1");
  ASSERT_EQ(r.code, 0) << r.err;
  const ss::mesh::Mesh mesh = ss::mesh::load(obj);
  ss::render::CameraOptions cam;
  cam.width = 96;
  cam.height = 64;
  cam.azimuth = 10;
  cam.elevation = 5;
  ss::render::Renderer renderer;
  ss::render::SurfaceMap surface;
  renderer.render(mesh, ss::render::frame(mesh.bounding_sphere(), cam), ss::kDefaultBand, surface);
  const auto lib = ss::render::motion_to_neighbours(renderer, surface, mesh, cam, 3, -1);
  for (const auto& [name, field] : {std::pair<const char*, const ss::motion::MotionField*>{"d/motion_next.exr", &lib.next},
                                    {"d/motion_prev.exr", &lib.previous}}) {
    const ss::motion::MotionField file = ss::motion::read_motion(dir.file(name));
    EXPECT_EQ(cv::norm(file.motion, field->motion, cv::NORM_INF), 0) << name;
    EXPECT_EQ(cv::norm(file.disocclusion, field->disocclusion, cv::NORM_INF), 0) << name;
  }
  EXPECT_GT(cv::countNonZero(lib.next.disocclusion), 0);
  // The stylised picture is the one rendered without the motion.
  ASSERT_EQ(run(dir, common + "--out " + dir.file("plain.png")).code, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("m.png")), ss::load_rgb8(dir.file("plain.png")), cv::NORM_INF), 0);
  // The steps only move the dump's neighbouring frames: refused without --dump, and past the pole.
  EXPECT_EQ(run(dir, common + "--out " + dir.file("x.png") + " --azimuth-step 3").code, 2);
  EXPECT_EQ(run(dir, common + "--out " + dir.file("x.png") + " --dump " + dir.file("e") + " --elevation-step 86").code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}
#endif

}  // namespace
