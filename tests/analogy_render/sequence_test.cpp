// analogy_render's sequences: a turntable in one call (the same bytes twice, per-frame --stats,
// the temporal fields recorded), its video, its dump, a mesh sequence, and the refusals, each one line on
// stderr with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "inputs.hpp"
#ifdef SS_APP_HAS_VIDEO
#include "ss/video/video.hpp"
#endif

namespace {

using namespace ss::testing::analogy_render;
using ss::testing::TempDir;
namespace fs = std::filesystem;

const std::string kBunny = std::string(SS_SOURCE_DIR) + "/data/meshes/bunny.obj";
const std::string kSmall = " --style pencil_hatching --width 64 --height 64 --ortho --quiet";

int files_in(const std::string& folder) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++n;
  return n;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(AnalogyRenderSequence, ATurntableInOneCallGivesTheSameBytesTwice) {
  TempDir dir;
  fs::create_directories(dir.file("a"));
  fs::create_directories(dir.file("b"));
  const std::string args = kSmall + " --mesh " + kBunny + " --frames 3 --orbit 6";
  const Outcome a = run(dir, args + " --out " + dir.file("a/t_%03d.png") + " --stats " + dir.file("a.json"));
  ASSERT_EQ(a.code, 0) << a.err;
  const Outcome b = run(dir, args + " --out " + dir.file("b/t_%03d.png"));
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(files_in(dir.file("a")), 3);
  for (const char* name : {"t_000.png", "t_001.png", "t_002.png"}) {
    EXPECT_EQ(slurp(dir.file(std::string("a/") + name)), slurp(dir.file(std::string("b/") + name))) << name;
  }
  EXPECT_NE(slurp(dir.file("a/t_001.png")), slurp(dir.file("a/t_002.png")));
  const nlohmann::json j = nlohmann::json::parse(slurp(dir.file("a.json")));
  ASSERT_EQ(j["frames"].size(), 3u);
  EXPECT_EQ(j["frames"][2]["camera"]["azimuth"], 4.0);
  EXPECT_GT(j["frames"][1]["pixels"]["kept"], 0);  // the temporal mode is on by default
  EXPECT_EQ(j["parameters"]["sequence"]["temporal"], "on");
  for (const char* stage : {"render", "motion", "synthesis", "write", "total"}) {
    EXPECT_TRUE(j["frames"][1]["timings_ms"].contains(stage)) << stage;
  }
  // --temporal off: independent frames, none kept.
  const Outcome off = run(dir, args + " --temporal off --out " + dir.file("b/t_%03d.png") + " --stats " + dir.file("b.json"));
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("b.json")))["frames"][1]["pixels"]["kept"], 0);
}

#ifdef SS_APP_HAS_VIDEO
// --video: an H.264 MP4 of the frames written, at --fps, each frame close to its PNG (H.264 is
// lossy and 4:2:0, so close, not equal).
TEST(AnalogyRenderSequence, TheVideoHoldsTheFramesAsWritten) {
  TempDir dir;
  fs::create_directories(dir.file("out"));
  const Outcome r = run(dir, kSmall + " --mesh " + kBunny + " --frames 4 --orbit 12 --out " + dir.file("out/t_%d.png") +
                                 " --video " + dir.file("out/turn.mp4") + " --fps 12");
  ASSERT_EQ(r.code, 0) << r.err;
  const ss::video::VideoInfo info = ss::video::probe_video(dir.file("out/turn.mp4"));
  EXPECT_EQ(info.frames, 4);
  EXPECT_EQ(info.size, cv::Size(64, 64));
  EXPECT_NEAR(info.fps, 12, 1e-6);
  EXPECT_EQ(info.codec, "avc1");
  const std::vector<cv::Mat> frames = ss::video::read_video(dir.file("out/turn.mp4"));
  ASSERT_EQ(frames.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    cv::Mat png;
    cv::cvtColor(cv::imread(dir.file("out/t_" + std::to_string(i) + ".png"), cv::IMREAD_COLOR), png, cv::COLOR_BGR2RGB);
    EXPECT_GT(cv::PSNR(frames[i], png), 30.0) << "frame " << i;  // measured 33-35 dB at 64 px
  }
  EXPECT_LT(cv::PSNR(frames[0], frames[3]), cv::PSNR(frames[0], frames[1])) << "the model turns";
}
#endif

// --dump PATTERN: each frame's maps in a folder of its own, with its motion to the previous frame
// and to the next (none before the first, none after the last); they are the still's at that
// view with the frames' step (--azimuth-step), byte for byte.
TEST(AnalogyRenderSequence, ADumpHoldsEachFramesMapsAndMotions) {
  TempDir dir;
  const std::string mesh = kSmall + " --mesh " + kBunny;
  const Outcome r = run(dir, mesh + " --frames 3 --orbit 6 --out " + dir.file("t_%d.png") + " --dump " + dir.file("d_%d"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto has = [&](const std::string& f) { return fs::exists(dir.file(f)); };
  for (const char* f : {"normals.png", "mask.png", "envmap.png", "source.png"}) {
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(has("d_" + std::to_string(i) + "/" + f)) << i << " " << f;
  }
  EXPECT_FALSE(has("d_0/motion_prev.exr"));
  EXPECT_TRUE(has("d_0/motion_next.exr"));
  EXPECT_TRUE(has("d_2/motion_prev.exr"));
  EXPECT_FALSE(has("d_2/motion_next.exr"));
  const Outcome still = run(dir, mesh + " --azimuth 2 --azimuth-step 2 --out " + dir.file("s.png") + " --dump " + dir.file("still"));
  ASSERT_EQ(still.code, 0) << still.err;
  for (const char* f : {"normals.png", "motion_next.exr", "motion_prev.exr"}) {
    EXPECT_EQ(slurp(dir.file(std::string("d_1/") + f)), slurp(dir.file(std::string("still/") + f))) << f;
  }
}

// The bunny's vertices, each moved by `shift` in x (0.3 is about 1.4 px at 64 px), in the file's order (a deforming sequence
// keeps the vertex order).
std::string shifted(const std::string& obj, double shift) {
  std::istringstream in(obj);
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x, y, z;
      v >> x >> y >> z;
      out << "v " << x + shift << " " << y << " " << z << "\n";
    } else {
      out << line << "\n";
    }
  }
  return out.str();
}

// --mesh-sequence: one frame a file, the motion from the vertices; the temporal mode carries the
// sources along it, and the same files give the same bytes.
TEST(AnalogyRenderSequence, AMeshSequenceCarriesTheSourcesAlongItsVertices) {
  TempDir dir;
  fs::create_directories(dir.file("a"));
  fs::create_directories(dir.file("b"));
  const std::string bunny = slurp(kBunny);
  for (int i = 0; i < 3; ++i) write_text(dir.file("bunny_" + std::to_string(i) + ".obj"), shifted(bunny, 0.3 * i));
  const std::string args = kSmall + " --mesh-sequence " + dir.file("bunny_%d.obj");
  const Outcome a = run(dir, args + " --out " + dir.file("a/t_%d.png") + " --stats " + dir.file("a.json"));
  ASSERT_EQ(a.code, 0) << a.err;
  const Outcome b = run(dir, args + " --out " + dir.file("b/t_%d.png"));
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(files_in(dir.file("a")), 3);
  for (int i = 0; i < 3; ++i) {
    const std::string name = "t_" + std::to_string(i) + ".png";
    EXPECT_EQ(slurp(dir.file("a/" + name)), slurp(dir.file("b/" + name))) << name;
  }
  EXPECT_NE(slurp(dir.file("a/t_0.png")), slurp(dir.file("a/t_2.png"))) << "the bunny moves";
  const nlohmann::json j = nlohmann::json::parse(slurp(dir.file("a.json")));
  ASSERT_EQ(j["frames"].size(), 3u);
  for (int i = 1; i < 3; ++i) {
    // Many drawn pixels keep the source carried along the vertices' motion (measured 0.39-0.45).
    const nlohmann::json& p = j["frames"][i]["pixels"];
    const double drawn = p["object"].get<double>() + p["band"].get<double>();
    EXPECT_GT(p["kept"].get<double>(), 0.3 * drawn) << "frame " << i << ": " << p.dump();
  }
  const Outcome off = run(dir, args + " --temporal off --out " + dir.file("b/t_%d.png") + " --stats " + dir.file("b.json"));
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("b.json")))["frames"][2]["pixels"]["kept"], 0);
}

// Each refusal: a non-zero exit, one line naming the input, and no output.
void expect_refused(const std::string& args, const std::string& says) {
  TempDir dir;
  fs::create_directories(dir.file("out"));
  write_text(dir.file("bad_path.json"), "{\"keyframes\": [{\"frame\": 0, \"azimuht\": 10}]}");
  // A mesh sequence whose second frame has another vertex count.
  write_text(dir.file("tri_0.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(dir.file("tri_1.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  std::string a = args;
  for (std::size_t at; (at = a.find("DIR/")) != std::string::npos;) a.replace(at, 4, dir.file(""));
  const Outcome r = run(dir, kSmall + " " + a + " --video " + dir.file("out/v.mp4"));
  EXPECT_NE(r.code, 0) << a;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  EXPECT_EQ(files_in(dir.file("out")), 0) << a;
}

TEST(AnalogyRenderSequence, RefusesBadSequencesInOneLineWritingNothing) {
  const std::string mesh = "--mesh " + kBunny + " ";
  expect_refused(mesh + "--frames 2 --orbit 10 --out DIR/out/t.png", "--out");
  expect_refused(mesh + "--frames 2 --orbit 10 --out DIR/out/t_%d.png --dump DIR/out/dump", "--dump");
  expect_refused(mesh + "--frames 0 --orbit 10 --out DIR/out/t_%d.png", "--frames");
  expect_refused(mesh + "--frames 2 --out DIR/out/t_%d.png", "--orbit");
  expect_refused("--mesh-sequence DIR/missing_%02d.obj --out DIR/out/t_%d.png", "missing_");
  expect_refused(mesh + "--camera-path DIR/bad_path.json --out DIR/out/t_%d.png", "azimuht");
  expect_refused("--mesh-sequence DIR/tri_%d.obj --out DIR/out/t_%d.png", "tri_1.obj");
}

}  // namespace
