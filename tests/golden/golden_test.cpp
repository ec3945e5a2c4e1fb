// Same bytes: a fixed set of runs of analogy_render and sphere_calibrate, each output hashed
// (FNV-1a 64 over the decoded pixels with their size and type, and over the JSON fields that carry
// results). A refactor must leave every hash as it is. A change meant to alter an output updates its
// row, and says so in its commit; SS_GOLDEN_PRINT=1 prints the table as the code now makes it.
//
// Runs are small (at most 200 px) so that the whole table takes a few seconds, but between them
// they reach both presets, every search, the orders, features, weightings, passes, the coherent
// mode's terms switched off one by one, one and two threads, mesh and normal-map inputs, both
// bundled meshes, the backgrounds, a plain-image style, and a calibration fed into a render.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/core.hpp"
#include "ss_testing/temp_dir.hpp"
#include "synthetic.hpp"

namespace {

namespace fs = std::filesystem;
using ss::testing::TempDir;

const std::string kData = std::string(SS_SOURCE_DIR) + "/data/";

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(const std::string& s) { add(s.data(), s.size()); }
};

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The decoded pixels with their size, depth and channel count.
std::string hash_image(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) return "missing";
  Fnv f;
  const int head[4] = {m.cols, m.rows, m.depth(), m.channels()};
  f.add(head, sizeof head);
  for (int y = 0; y < m.rows; ++y) f.add(m.ptr(y), m.cols * m.elemSize());
  return hex(f.h);
}

std::string hash_text(const std::string& s) {
  Fnv f;
  f.add(s);
  return hex(f.h);
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

int run(const std::string& program, const std::string& args, const TempDir& dir) {
  const std::string cmd = program + " " + args + " >" + dir.file("stdout.txt") + " 2>" + dir.file("stderr.txt");
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string stderr_of(const TempDir& dir) {
  std::ifstream in(dir.file("stderr.txt"));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The table: one row per output, the bytes the code must keep making. SS_GOLDEN_PRINT=1 prints
// it as the code makes it; only a change meant to alter an output regenerates that output's row.
const std::map<std::string, std::string> kExpected = {
#include "golden_hashes.inc"
};

class Golden : public ::testing::Test {
 protected:
  std::map<std::string, std::string> got_;
  void record(const std::string& key, const std::string& value) { got_[key] = value; }
  void check_all() {
    const bool print = std::getenv("SS_GOLDEN_PRINT") != nullptr;
    for (const auto& [k, v] : got_) {
      if (print) std::printf("    {\"%s\", \"%s\"},\n", k.c_str(), v.c_str());
      const auto it = kExpected.find(k);
      if (it == kExpected.end()) {
        ADD_FAILURE() << "no expected hash for " << k << " (got " << v << ")";
      } else {
        EXPECT_EQ(v, it->second) << k;
      }
    }
  }
};

struct RenderRun {
  std::string name, args;
};

// Every run renders at most 200 x 200 px; the mesh runs through OSMesa, the rest from normal maps.
std::vector<RenderRun> render_runs(const std::string& normals, const std::string& mask) {
  const std::string bunny = "--mesh " + kData + "meshes/bunny.obj --width 160 --height 160";
  const std::string knot = "--mesh " + kData + "meshes/torus_knot.obj --width 150 --height 130";
  const std::string nm = "--normals " + normals + " --mask " + mask;
  const std::string pencil = "--style " + kData + "styles/pencil_hatching.json";
  const std::string outlined = "--style " + kData + "styles/toon_grain_outlined.json";
  const std::string stipple = "--style " + kData + "styles/ink_stipple.json";
  const std::string wash = "--style " + kData + "styles/watercolor_wash.json";
  return {
      {"default_bunny", pencil + " " + bunny + " --threads 1"},
      {"default_bunny_threads2", pencil + " " + bunny + " --threads 2"},
      {"paper_bunny", pencil + " " + bunny + " --preset paper --threads 1"},
      {"paper_bunny_threads2", pencil + " " + bunny + " --preset paper --threads 2"},
      {"default_knot_ortho", outlined + " " + knot + " --ortho --azimuth 30 --elevation 20"},
      {"paper_knot_fov", outlined + " " + knot + " --preset paper --fov 40 --azimuth -50"},
      {"default_normals", stipple + " " + nm + " --threads 1"},
      {"default_normals_threads2", stipple + " " + nm + " --threads 2"},
      {"paper_normals", stipple + " " + nm + " --preset paper"},
      {"coherent_terms_off", wash + " " + nm +
                                 " --rim_anchor 0 --band_guide 0 --tone_balance 0 --tone_feedback 0 --coherence off"},
      {"coherent_shift", wash + " " + nm + " --tone_shift 0.4 --shift_speed 0.5 --shift_speed_span 2"},
      {"coherent_wide", outlined + " " + nm + " --window 5 --patch 7 --sigma 1.5 --position_weight 0.01"},
      {"coherent_passes", pencil + " " + nm + " --passes 2 --tone_inset 0.95"},
      {"paper_noise", pencil + " " + nm + " --preset paper --init noise --seed 7"},
      {"coherent_tone_guide", pencil + " " + nm + " --tone_weight 1 --tone_sigma 4 --feedback_radius 2"},
      {"paper_random_rgb", stipple + " " + nm + " --preset paper --order random --seed 5 --feature rgb"},
      {"paper_interval_uniform", pencil + " " + nm + " --preset paper --order interval --interval 3 --weighting uniform"},
      {"paper_passes_threads2", wash + " " + nm + " --preset paper --passes 2 --inset 0.9 --threads 2"},
      {"targeted_no_silhouette", outlined + " " + nm + " --search targeted --silhouette off"},
      {"targeted_band6", outlined + " " + nm + " --search targeted --band 6 --window 3"},
      {"envmap", pencil + " " + nm + " --search envmap"},
      {"full_flann", stipple + " " + nm + " --search full-flann --quiet"},
      {"full_flann_levels", pencil + " " + nm + " --search full-flann --levels 2 --kappa 2 --quiet"},
      {"background_transparent", pencil + " " + nm + " --background transparent"},
      {"background_colour", pencil + " " + nm + " --background '#203040'"},
  };
}

// An ellipsoid's normals, written as the 16-bit PNG normal map and mask the app reads.
void write_normal_map(const std::string& normals, const std::string& mask_path) {
  const int W = 200, H = 150;
  cv::Mat n(H, W, CV_32FC3, cv::Scalar(0, 0, 0)), mask(H, W, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double X = (x - 97.3) / 80.0, Y = -(y - 76.1) / 55.0, rr = X * X + Y * Y;
      if (rr >= 1) continue;
      cv::Vec3d v(X / 80.0, Y / 55.0, std::sqrt(1 - rr) / 60.0);
      v /= cv::norm(v);
      n.at<cv::Vec3f>(y, x) = cv::Vec3f(v);
      mask.at<uchar>(y, x) = 255;
    }
  const ss::GBuffer gb = ss::gbuffer_from_normals(n, mask, 10);
  ss::write_image(normals, ss::encode_normals(gb, CV_16U));
  ss::write_image(mask_path, mask);
}

// The stats JSON's parameters with the paths cut to their file names.
std::string parameters_text(const std::string& stats) {
  nlohmann::json p = read_json(stats)["parameters"];
  for (const char* k : {"style", "out", "mesh", "normals", "mask"}) {
    if (p.contains(k)) p[k] = fs::path(p[k].get<std::string>()).filename().string();
  }
  return p.dump();
}

TEST_F(Golden, AnalogyRenderOutputsAreUnchanged) {
  TempDir dir;
  const std::string normals = dir.file("normals.png"), mask = dir.file("mask.png");
  write_normal_map(normals, mask);
  for (const auto& r : render_runs(normals, mask)) {
    const std::string out = dir.file(r.name + ".png"), dump = dir.file(r.name + "_dump"),
                      stats = dir.file(r.name + ".json");
    const int code = run(ANALOGY_RENDER, r.args + " --out " + out + " --dump " + dump + " --stats " + stats, dir);
    ASSERT_EQ(code, 0) << r.name << ": " << stderr_of(dir);
    record(r.name + ".out", hash_image(out));
    record(r.name + ".source", hash_image(dump + "/source.png"));
    record(r.name + ".parameters", hash_text(parameters_text(stats)));
    if (r.name.rfind("default_bunny", 0) == 0 || r.name.rfind("paper_knot", 0) == 0) {
      record(r.name + ".normals", hash_image(dump + "/normals.png"));
      record(r.name + ".mask", hash_image(dump + "/mask.png"));
    }
  }
  // The thread count never changes the bytes (independent of the table).
  for (const std::string run : {"default_bunny", "paper_bunny", "default_normals"}) {
    for (const std::string part : {".out", ".source"}) {
      EXPECT_EQ(got_[run + part], got_[run + "_threads2" + part]) << run << part;
    }
  }
  check_all();
}

// A plain-image style with --disc, and a seeded synthetic scan calibrated (with and without Ceres,
// and with a hint) and then rendered from.
TEST_F(Golden, CalibrationAndPlainImageStylesAreUnchanged) {
  TempDir dir;
  const std::string normals = dir.file("normals.png"), mask = dir.file("mask.png");
  write_normal_map(normals, mask);
  for (const std::uint64_t seed : {1u, 6u}) {
    const auto c = ss::calib::sets::make_case(seed);
    const std::string scan = dir.file("scan" + std::to_string(seed) + ".png");
    ss::write_image(scan, c.rgb);
    struct Calib {
      std::string name, args;
    };
    const std::string s = std::to_string(seed);
    const std::vector<Calib> calibs = {
        {"calib" + s, ""},
        {"calib" + s + "_norefine", "--no-refine --size 128"},
        {"calib" + s + "_ellipse_hint",
         "--shape ellipse --hint " + std::to_string(int(c.truth.cx)) + "," + std::to_string(int(c.truth.cy)) + "," +
             std::to_string(int(c.truth.a))},
    };
    for (const auto& k : calibs) {
      const std::string json = dir.file(k.name + ".json");
      const int code = run(SPHERE_CALIBRATE, scan + " --out " + json + " " + k.args, dir);
      ASSERT_EQ(code, 0) << k.name << ": " << stderr_of(dir);
      const nlohmann::json j = read_json(json);
      record(k.name + ".atlas", hash_image((fs::path(json).parent_path() / j["atlas"]["image"].get<std::string>()).string()));
      record(k.name + ".fit", hash_text(j["ellipse"].dump() + j["initial"].dump() + j["fit"]["inliers"].dump() +
                                        j["fit"]["shape"].dump() + j["atlas"].dump()));
    }
    const std::string out = dir.file("from_calib" + s + ".png");
    ASSERT_EQ(run(ANALOGY_RENDER,
                  "--style " + dir.file("calib" + s + ".json") + " --normals " + normals + " --mask " + mask +
                      " --out " + out,
                  dir),
              0)
        << stderr_of(dir);
    record("from_calib" + s + ".out", hash_image(out));
  }
  // A plain image of a sphere as the style, its disc given on the command line.
  const std::string img = kData + "styles/ink_stipple.png";
  const nlohmann::json atlas = read_json(kData + "styles/ink_stipple.json");
  const auto cx = atlas["atlas"]["center"][0].get<double>(), cy = atlas["atlas"]["center"][1].get<double>(),
             r = atlas["atlas"]["radius"].get<double>();
  for (const std::string preset : {"coherent", "paper"}) {
    const std::string out = dir.file("plain_" + preset + ".png");
    const std::string disc = std::to_string(cx) + "," + std::to_string(cy) + "," + std::to_string(r);
    ASSERT_EQ(run(ANALOGY_RENDER,
                  "--style " + img + " --disc " + disc + " --normals " + normals + " --mask " + mask + " --preset " +
                      preset + " --out " + out,
                  dir),
              0)
        << stderr_of(dir);
    record("plain_" + preset + ".out", hash_image(out));
  }
  check_all();
}

}  // namespace
