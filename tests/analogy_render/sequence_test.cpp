// analogy_render's sequences: a turntable in one call (the same bytes twice, per-frame --stats,
// the temporal fields recorded), and the refusals, each one line on stderr with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "inputs.hpp"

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
  expect_refused(mesh + "--frames 0 --orbit 10 --out DIR/out/t_%d.png", "--frames");
  expect_refused(mesh + "--frames 2 --out DIR/out/t_%d.png", "--orbit");
  expect_refused("--mesh-sequence DIR/missing_%02d.obj --out DIR/out/t_%d.png", "missing_");
  expect_refused(mesh + "--camera-path DIR/bad_path.json --out DIR/out/t_%d.png", "azimuht");
  expect_refused("--mesh-sequence DIR/tri_%d.obj --out DIR/out/t_%d.png", "tri_1.obj");
}

}  // namespace
