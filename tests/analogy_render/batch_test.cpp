// Batches: several meshes and views in one call write the bytes the single calls write, the
// manifest lists exactly the files written, and patterns that would collide are refused first.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inputs.hpp"

#if SS_APP_HAS_MESH
namespace {

namespace fs = std::filesystem;
using namespace ss::testing::analogy_render;
using ss::testing::TempDir;

// Every file under `root`, relative to it.
std::set<std::string> files_under(const fs::path& root) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), root).string());
  }
  return out;
}

TEST(AnalogyRenderBatch, WritesTheSingleCallsBytesAndAManifestOfExactlyTheFilesWritten) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string ball = dir.write("ball.obj", icosphere_obj());
  const std::string egg = dir.write("egg.obj", icosphere_obj(0.7, 1.2, 0.8));
  fs::create_directories(dir.file("out"));
  const std::string common = "--style " + in.atlas + " --width 64 --height 48 --threads 2";
  const Outcome r = run(dir, common + " --mesh " + ball + " --mesh " + egg + " --azimuth 0,40 --elevation 0,-25" +
                                 " --out " + dir.file("out/{mesh}_{azimuth}_{elevation}.png") + " --stats " +
                                 dir.file("out/{index}.json") + " --dump " + dir.file("out/d{index}") + " --manifest " +
                                 dir.file("out/manifest.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(slurp(dir.file("out/manifest.json")));
  ASSERT_EQ(m["renders"].size(), 8u);
  // The manifest's files are exactly the files in the folder (the manifest aside).
  std::set<std::string> listed;
  for (const auto& f : m["files"]) listed.insert(fs::relative(f.get<std::string>(), dir.file("out")).string());
  EXPECT_EQ(listed.size(), m["files"].size()) << "a file listed twice";
  std::set<std::string> present = files_under(dir.file("out"));
  present.erase("manifest.json");
  EXPECT_EQ(listed, present);
  EXPECT_EQ(present.size(), 8u * (1 + 1 + 4));  // image, stats, four dumped images
  EXPECT_EQ(ss::testing::count_temporaries(dir.file("out")), 0);
  // Order: meshes as given, then elevations, then azimuths; each render the bytes of its single call.
  std::size_t index = 0;
  for (const std::string& mesh : {ball, egg}) {
    for (const std::string elevation : {"0", "-25"}) {
      for (const std::string azimuth : {"0", "40"}) {
        SCOPED_TRACE(mesh + " " + azimuth + " " + elevation);
        const nlohmann::json& job = m["renders"][index];
        const std::string stem = fs::path(mesh).stem().string();
        const std::string out = dir.file("out/" + stem + "_" + azimuth + "_" + elevation + ".png");
        EXPECT_EQ(job["index"], index);
        EXPECT_EQ(job["mesh"], mesh);
        EXPECT_EQ(job["out"], out);
        EXPECT_EQ(job["azimuth"], std::stod(azimuth));
        EXPECT_EQ(job["elevation"], std::stod(elevation));
        const std::string single = dir.file("single.png"), dump = dir.file("single_dump");
        ASSERT_EQ(run(dir, common + " --mesh " + mesh + " --azimuth " + azimuth + " --elevation " + elevation +
                               " --out " + single + " --dump " + dump).code,
                  0);
        const std::string batch = slurp(out);
        ASSERT_FALSE(batch.empty());
        EXPECT_EQ(batch, slurp(single)) << "the batch's output differs from the single call's";
        for (const char* f : {"normals.png", "mask.png", "envmap.png", "source.png"}) {
          EXPECT_EQ(slurp(dir.file("out/d" + std::to_string(index) + "/" + f)), slurp(dump + "/" + f)) << f;
        }
        const nlohmann::json stats = nlohmann::json::parse(slurp(dir.file("out/" + std::to_string(index) + ".json")));
        EXPECT_EQ(stats["parameters"]["mesh"], mesh);
        EXPECT_EQ(stats["parameters"]["out"], out);
        EXPECT_EQ(stats["parameters"]["camera"]["azimuth"], std::stod(azimuth));
        ++index;
      }
    }
  }
  // The views differ from each other: the camera really moved.
  EXPECT_NE(slurp(dir.file("out/ball_0_0.png")), slurp(dir.file("out/ball_40_0.png")));
  EXPECT_NE(slurp(dir.file("out/egg_0_0.png")), slurp(dir.file("out/egg_0_-25.png")));
}

TEST(AnalogyRenderBatch, PatternsThatWouldCollideAreRefusedBeforeAnyWork) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string ball = dir.write("ball.obj", icosphere_obj());
  const std::string egg = dir.write("egg.obj", icosphere_obj(0.7, 1.2, 0.8));
  fs::create_directories(dir.file("other"));
  const std::string ball2 = dir.write("other/ball.obj", icosphere_obj(1.1, 1, 1));
  fs::create_directories(dir.file("out"));
  const std::string style = "--style " + in.atlas + " --width 32 --height 32";
  const std::pair<std::string, std::string> cases[] = {
      {" --mesh " + ball + " --mesh " + egg + " --out " + dir.file("out/same.png"),
       "2 renders would write to this one name; add {mesh}, {azimuth}, {elevation} or {index} to the pattern"},
      {" --mesh " + ball + " --azimuth 0,90 --out " + dir.file("out/{mesh}.png"), "2 renders would write"},
      {" --mesh " + ball + " --mesh " + ball2 + " --out " + dir.file("out/{mesh}.png"), "2 renders would write"},
      {" --mesh " + ball + " --azimuth 0,90 --out " + dir.file("out/{azimuth}.png") + " --stats " + dir.file("out/s.json"),
       "--stats '"},
      {" --mesh " + ball + " --out " + dir.file("out/{bogus}.png"), "unknown placeholder {bogus}"},
      {" --mesh " + ball + " --out " + dir.file("out/{mesh.png"), "a '{' without its '}'"},
      {" --normals " + in.normals + " --out " + dir.file("out/{mesh}.png"), "{mesh} needs --mesh"},
      {" --normals " + in.normals + " --azimuth 0,90 --out " + dir.file("out/{index}.png"), "several views need --mesh"},
      {" --mesh " + ball + " --mesh " + egg + " --out " + dir.file("out/{mesh}/x.png"), "folder"},
      {" --mesh " + ball + " --out " + dir.file("out/{index}.png") + " --manifest " + dir.file("out/0.png"),
       "--manifest '"},
  };
  for (const auto& [extra, says] : cases) {
    const Outcome r = run(dir, style + extra);
    EXPECT_EQ(r.code, 2) << extra << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << extra << ": " << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir.file("out")));
}

}  // namespace
#endif
