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

#include "ss/core/core.hpp"
#include "ss/synth/synth.hpp"
#if SS_APP_HAS_MESH
#include "ss/mesh/mesh.hpp"
#include "ss/render/motion.hpp"
#endif
#include "ss_testing/temp_dir.hpp"

namespace {

using ss::testing::TempDir;

struct Outcome {
  int code;
  std::string err;
};

Outcome run(const TempDir& dir, const std::string& args) {
  const std::string err = dir.file("stderr.txt");
  const std::string cmd = std::string(ANALOGY_RENDER) + " " + args + " 2>" + err + " >/dev/null";
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// A noisy shaded sphere as a plain image (disc at 40, 40 radius 30 in an 81 x 81 image) and as an
// atlas JSON; an ellipsoid normal map and mask.
struct Inputs {
  std::string image, atlas, normals, mask;
  ss::StyleAtlas style;
  ss::GBuffer gb;
};

Inputs make_inputs(const TempDir& dir) {
  Inputs in;
  cv::Mat img(81, 81, CV_8UC3);
  ss::Rng rng(3);
  for (int y = 0; y < 81; ++y)
    for (int x = 0; x < 81; ++x) {
      const double nx = (x - 40) / 30.0, ny = -(y - 40) / 30.0, rr = nx * nx + ny * ny;
      const double shade = rr < 1 ? 60 + 160 * std::max(0.0, -0.4 * nx + 0.5 * ny + 0.77 * std::sqrt(1 - rr)) : 235;
      const auto v = static_cast<uchar>(std::clamp(shade + rng.uniform(-30, 30), 0.0, 255.0));
      img.at<cv::Vec3b>(y, x) = {v, static_cast<uchar>(v * 0.9), static_cast<uchar>(v * 0.8)};
    }
  in.image = dir.file("sphere.png");
  ss::write_image(in.image, img);
  in.style = ss::StyleAtlas::from_image(img, 40, 40, 30, 16, cv::Vec3b(235, 211, 188));
  in.atlas = dir.file("sphere.json");
  ss::save_atlas(in.atlas, in.style);
  cv::Mat normals(70, 90, CV_32FC3, cv::Scalar(0, 0, 0)), mask(70, 90, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < 70; ++y)
    for (int x = 0; x < 90; ++x) {
      const double X = (x - 45) / 32.0, Y = -(y - 35) / 22.0, rr = X * X + Y * Y;
      if (rr >= 1) continue;
      cv::Vec3d n(X / 32.0, Y / 22.0, std::sqrt(1 - rr) / 20.0);
      n /= cv::norm(n);
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(n);
      mask.at<uchar>(y, x) = 255;
    }
  ss::GBuffer gb = ss::gbuffer_from_normals(normals, mask, 10);
  in.normals = dir.file("normals.png");
  in.mask = dir.file("mask.png");
  ss::write_image(in.normals, ss::encode_normals(gb, CV_16U));
  ss::write_image(in.mask, mask);
  in.gb = ss::load_gbuffer(in.normals, in.mask, 10);  // what the app will see, after quantisation
  return in;
}

TEST(AnalogyRender, RendersNormalsLikeTheLibraryAndWritesStatsAndDump) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const Outcome r = run(dir, "--style " + in.atlas + " --normals " + in.normals + " --mask " + in.mask + " --out " +
                             dir.file("out.png") + " --stats " + dir.file("stats.json") + " --dump " + dir.file("dump"));
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat out = ss::load_rgb8(dir.file("out.png"));
  const ss::synth::Result lib = ss::synth::synthesize(ss::load_atlas(in.atlas), in.gb, ss::synth::Options{});
  EXPECT_EQ(cv::norm(out, lib.rgb, cv::NORM_INF), 0);

  std::ifstream sf(dir.file("stats.json"));
  const nlohmann::json s = nlohmann::json::parse(sf);
  for (const char* k : {"load", "render", "init", "synthesis", "silhouette", "write", "total"}) {
    ASSERT_TRUE(s["timings_ms"].contains(k)) << k;
    EXPECT_GE(s["timings_ms"][k].get<double>(), 0.0) << k;
  }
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
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("p.png")), paper.rgb, cv::NORM_INF), 0);
  std::ifstream sf(dir.file("p.json"));
  const nlohmann::json s = nlohmann::json::parse(sf);
  EXPECT_EQ(s["parameters"]["search"], "targeted");
  EXPECT_EQ(s["parameters"]["window"], 5);
  EXPECT_EQ(s["parameters"]["preset"], "paper");
  // An explicit flag overrides the preset, before or after it.
  ss::synth::Options w3 = ss::synth::preset("paper");
  w3.window = 3;
  const cv::Mat lib3 = ss::synth::synthesize(atlas, in.gb, w3).rgb;
  ASSERT_EQ(run(dir, base + " --preset paper --window 3 --out " + dir.file("a.png")).code, 0);
  ASSERT_EQ(run(dir, base + " --window 3 --preset=paper --out " + dir.file("b.png")).code, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("a.png")), lib3, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("b.png")), lib3, cv::NORM_INF), 0);
  ASSERT_EQ(run(dir, base + " --preset coherent --out " + dir.file("c.png")).code, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("c.png")), ss::synth::synthesize(atlas, in.gb, ss::synth::Options{}).rgb,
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
  const ss::synth::Result lib = ss::synth::synthesize(ss::StyleAtlas::from_image(ss::load_rgb8(in.image), 40, 40, 30, 16),
                                                      in.gb, ss::synth::Options{});
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("a.png")), lib.rgb, cv::NORM_INF), 0);

  ASSERT_EQ(run(dir, base + " --out " + dir.file("t.png") + " --background transparent").code, 0);
  cv::Mat alpha;
  const cv::Mat rgb = ss::load_rgb8(dir.file("t.png"), &alpha);
  ASSERT_FALSE(alpha.empty());
  EXPECT_EQ(cv::norm(alpha, lib.coverage, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(rgb, lib.rgb, cv::NORM_INF), 0);

  ASSERT_EQ(run(dir, base + " --out " + dir.file("c.png") + " --background 10,20,30").code, 0);
  const cv::Mat c = ss::load_rgb8(dir.file("c.png"));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(c.at<cv::Vec3b>(35, 45), lib.rgb.at<cv::Vec3b>(35, 45));
  ASSERT_EQ(run(dir, base + " --out " + dir.file("h.png") + " --background '#0a141e'").code, 0);
  EXPECT_EQ(cv::norm(ss::load_rgb8(dir.file("h.png")), c, cv::NORM_INF), 0);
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
// An octahedron refined twice onto the unit sphere, as OBJ text.
std::string icosphere_obj() {
  std::vector<cv::Vec3d> v{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<cv::Vec3i> f{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < 3; ++level) {
    std::vector<cv::Vec3i> g;
    for (const cv::Vec3i& t : f) {
      int m[3];
      for (int e = 0; e < 3; ++e) {
        v.push_back(cv::normalize(v[t[e]] + v[t[(e + 1) % 3]]));
        m[e] = int(v.size()) - 1;
      }
      g.push_back({t[0], m[0], m[2]});
      g.push_back({m[0], t[1], m[1]});
      g.push_back({m[2], m[1], t[2]});
      g.push_back({m[0], m[1], m[2]});
    }
    f = g;
  }
  std::ostringstream os;
  for (const auto& p : v) os << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& t : f) os << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return os.str();
}

TEST(AnalogyRender, RendersAMesh) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string obj = dir.write("ball.obj", icosphere_obj());
  const Outcome r = run(dir, "--style " + in.atlas + " --mesh " + obj + " --width 96 --height 64 --out " +
                                 dir.file("m.png") + " --stats " + dir.file("m.json") + " --dump " + dir.file("d"));
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat out = ss::load_rgb8(dir.file("m.png"));
  EXPECT_EQ(out.size(), cv::Size(96, 64));
  std::ifstream sf(dir.file("m.json"));
  const nlohmann::json s = nlohmann::json::parse(sf);
  EXPECT_GT(s["pixels"]["object"].get<int>(), 1000);  // a ball filling 90% of the short side
  EXPECT_GT(s["pixels"]["band"].get<int>(), 100);
  EXPECT_GT(s["timings_ms"]["render"].get<double>(), 0.0);
  // The dumped G-buffer rendered through --normals gives the same picture.
  ASSERT_EQ(run(dir, "--style " + in.atlas + " --normals " + dir.file("d/normals.png") + " --mask " +
                         dir.file("d/mask.png") + " --out " + dir.file("n.png")).code, 0);
  EXPECT_LT(cv::norm(out, ss::load_rgb8(dir.file("n.png")), cv::NORM_L1) / (96.0 * 64 * 3), 8.0);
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
