// The programs speak one grammar: --version prints the project's version, --help ends with
// two examples and exactly the exit codes that app can return, a misspelt flag names the nearest
// real one, and a snake_case spelling is the kebab-case flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include "ss_testing/temp_dir.hpp"

namespace {

using ss::testing::TempDir;

struct Outcome {
  int code;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Outcome run(const TempDir& dir, const std::string& program, const std::string& args) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const int status = std::system((program + " " + args + " >" + out + " 2>" + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

struct App {
  std::string name, path;
  std::string exit_codes;  // the --help line
  std::string misspelt, nearest;
};

const std::string kWith4 =
    "Exit codes: 0 ok, 1 other failure, 2 bad or contradicting flags, 3 bad input file, 4 nothing found (no sphere), "
    "5 interrupted (SIGINT/SIGTERM; nothing half-written).";
const std::string kWithout4 =
    "Exit codes: 0 ok, 1 other failure, 2 bad or contradicting flags, 3 bad input file, 5 interrupted "
    "(SIGINT/SIGTERM; nothing half-written).";

const std::string kServer =
    "Exit codes: 0 ok, 1 other failure, 2 bad or contradicting flags, 5 interrupted (SIGINT/SIGTERM; nothing "
    "half-written).";

std::vector<App> apps() {
  return {{"analogy_render", ANALOGY_RENDER, kWith4, "--widht", "--width"},
          {"sphere_calibrate", SPHERE_CALIBRATE, kWith4, "--overley", "--overlay"},
          {"make_style", MAKE_STYLE, kWithout4, "--hatch-spasing", "--hatch-spacing"},
          {"render_gbuffer", RENDER_GBUFFER, kWithout4, "--azimut", "--azimuth"},
          {"ss_imgdiff", SS_IMGDIFF, kWithout4, "--projection", "--projections"},
          {"ss_studio", SS_STUDIO, kServer, "--prot", "--port"}};
}

TEST(AppsCli, VersionIsTheProjectVersion) {
  TempDir dir;
  for (const App& a : apps()) {
    const Outcome r = run(dir, a.path, "--version");
    EXPECT_EQ(r.code, 0) << a.name;
    EXPECT_EQ(r.out, a.name + " " + SS_PROJECT_VERSION + " (stylespheres)\n");
  }
}

TEST(AppsCli, HelpEndsWithTwoExamplesAndTheAppsOwnExitCodes) {
  TempDir dir;
  for (const App& a : apps()) {
    SCOPED_TRACE(a.name);
    const Outcome r = run(dir, a.path, "--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(r.out.rfind("Usage: " + a.name + " ", 0), 0u);
    const std::size_t ex = r.out.find("\nExamples:\n");
    ASSERT_NE(ex, std::string::npos);
    const std::string examples = r.out.substr(ex + 11, r.out.find("\n\n", ex + 11) - ex - 11);
    EXPECT_EQ(examples.rfind("  " + a.name + " ", 0), 0u) << examples;
    EXPECT_NE(examples.find("\n  " + a.name + " "), std::string::npos) << examples;
    EXPECT_EQ(std::count(examples.begin(), examples.end(), '\n'), 1) << examples;
    EXPECT_NE(r.out.find("\n" + a.exit_codes + "\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\nOutput:\n"), std::string::npos);
  }
}

TEST(AppsCli, AMisspeltFlagNamesTheNearestRealOne) {
  TempDir dir;
  for (const App& a : apps()) {
    const Outcome r = run(dir, a.path, a.misspelt + " 1");
    EXPECT_EQ(r.code, 2) << a.name;
    EXPECT_EQ(r.err, a.name + ": unknown flag " + a.misspelt + ": did you mean " + a.nearest + "? (see --help)\n");
  }
}

// The snake_case spelling of a kebab-case flag reaches the same flag (its value is checked as
// that flag's, naming the kebab-case name).
TEST(AppsCli, SnakeCaseSpellingsAreTheKebabCaseFlags) {
  TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {ANALOGY_RENDER, "--style s.json --normals n.png --out o.png --tone_weight -1"},
      {MAKE_STYLE, "--hatch_spacing x"},
      {RENDER_GBUFFER, "--mesh m.obj --out n.png --weld_tolerance -1"},
      {SS_IMGDIFF, "a.png b.png --mask m.png --max_patches x"},
      {SPHERE_CALIBRATE, "scan.png --no_refine=maybe"}};
  const std::string kebab[] = {"--tone-weight", "--hatch-spacing", "--weld-tolerance", "--max-patches", "--no-refine"};
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    const Outcome r = run(dir, cases[i].first, cases[i].second);
    EXPECT_EQ(r.code, 2) << cases[i].second;
    EXPECT_NE(r.err.find(kebab[i] + " = "), std::string::npos) << r.err;
  }
}

// The mesh and camera flags mean the same in analogy_render and render_gbuffer: the same flags give
// the same G-buffer (analogy_render's --dump against render_gbuffer's files), and they matter.
TEST(AppsCli, MeshFlagsMeanTheSameInAnalogyRenderAndRenderGbuffer) {
  TempDir dir;
  const std::string mesh = std::string(SS_SOURCE_DIR) + "/data/meshes/bunny.obj";
  const std::string style = std::string(SS_SOURCE_DIR) + "/data/styles/pencil_hatching.json";
  const std::string view = "--mesh " + mesh + " --width 96 --height 80 --azimuth 30 --elevation 10 --ortho";
  const std::string flags[] = {"", "--weld --vertex-normals face --fill 0.6",
                               "--vertex-normals area --crease-angle-deg 40 --weld-tolerance 0.001 --weld on"};
  std::string previous;
  for (const std::string& f : flags) {
    SCOPED_TRACE(f);
    ASSERT_EQ(run(dir, RENDER_GBUFFER, view + " " + f + " --out " + dir.file("n.png") + " --mask-out " + dir.file("m.png")).code, 0);
    const Outcome r = run(dir, ANALOGY_RENDER, "--style " + style + " " + view + " " + f + " --out " + dir.file("o.png") +
                                                   " --dump " + dir.file("d"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(dir.file("d/normals.png")), slurp(dir.file("n.png")));
    EXPECT_EQ(slurp(dir.file("d/mask.png")), slurp(dir.file("m.png")));
    EXPECT_NE(slurp(dir.file("n.png")), previous) << "the flags changed nothing";
    previous = slurp(dir.file("n.png"));
  }
}

}  // namespace
