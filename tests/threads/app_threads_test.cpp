// analogy_render --threads 1 runs on one thread: a turntable of the bunny (its pipeline, OSMesa's
// own threads) and a still from a mesh start none (thread_counter.c, preloaded, counts them), and
// give the bytes of --threads 2, which starts some; and the control that the count sees OSMesa's threads.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "ss_testing/temp_dir.hpp"

namespace {

const std::string kData = std::string(SS_SOURCE_DIR) + "/data";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The threads analogy_render started with `args` (-1 when it failed or the count is missing), with
// OSMesa's settings unset (analogy_render keeps a value the environment gives them) or as `env` sets.
int threads_started(const ss::testing::TempDir& dir, const std::string& args, const std::string& env = "") {
  const std::string count = dir.file("count.txt");
  std::remove(count.c_str());
  const std::string cmd = "env -u LP_NUM_THREADS -u MESA_SHADER_CACHE_DISABLE " + env + " LD_PRELOAD=" +
                          std::string(THREAD_COUNTER) + " SS_THREADS_STARTED_FILE=" + count + " " + ANALOGY_RENDER +
                          " " + args + " --quiet 2>" + dir.file("stderr.txt") + " >/dev/null";
  if (std::system(cmd.c_str()) != 0) return -1;
  const std::string text = slurp(count);
  return text.empty() ? -1 : std::stoi(text);
}

// A still (1 file) or a turntable of 3 frames, at --threads 1 and 2: the files of both.
TEST(AppThreads, OneThreadStartsNoneAndGivesTheBytesOfTwo) {
  const ss::testing::TempDir dir;
  const std::string mesh = "--style " + kData + "/styles/pencil_hatching.json --mesh " + kData +
                           "/meshes/bunny.obj --width 96 --height 96";
  for (const int frames : {1, 3}) {
    const std::string flags = frames == 1 ? "" : " --frames 3 --orbit 12";
    const auto out = [&](const std::string& name, int i) {
      return dir.file(frames == 1 ? name + ".png" : name + "_0" + std::to_string(i) + ".png");
    };
    const std::string pattern = frames == 1 ? "" : "_%02d";
    EXPECT_EQ(threads_started(dir, mesh + flags + " --threads 1 --out " + dir.file("one" + pattern + ".png")), 0)
        << frames << ": " << slurp(dir.file("stderr.txt"));
    EXPECT_GT(threads_started(dir, mesh + flags + " --threads 2 --out " + dir.file("two" + pattern + ".png")), 0)
        << frames << ": " << slurp(dir.file("stderr.txt"));
    for (int i = 0; i < frames; ++i) {
      const std::string a = slurp(out("one", i)), b = slurp(out("two", i));
      EXPECT_FALSE(a.empty()) << out("one", i);
      EXPECT_EQ(a, b) << out("one", i);
    }
  }
}

// The control: llvmpipe's rasterisers, asked for by its own setting at --threads 1, are counted, so
// the count above sees OSMesa's threads.
TEST(AppThreads, TheCounterSeesOsmesasThreads) {
  const ss::testing::TempDir dir;
  const std::string args = "--style " + kData + "/styles/pencil_hatching.json --mesh " + kData +
                           "/meshes/bunny.obj --width 96 --height 96 --threads 1 --out " + dir.file("o.png");
  EXPECT_GE(threads_started(dir, args, "LP_NUM_THREADS=2"), 2) << slurp(dir.file("stderr.txt"));
}

}  // namespace
