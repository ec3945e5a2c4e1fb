// ss_imgdiff end to end: it prints what ss::metrics::compare computes, and refuses bad input with
// the documented exit codes.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "ss/core/exit_codes.hpp"
#include "ss/core/image_io.hpp"
#include "ss/core/rng.hpp"
#include "ss/metrics/metrics.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::metrics {
namespace {

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(SS_IMGDIFF) + " " + args + " 2>/dev/null";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

struct Files {
  ss::testing::TempDir dir;
  cv::Mat a, b, mask, source;
  Files() : a(48, 48, CV_8UC3), mask(48, 48, CV_8UC1, cv::Scalar(0)), source(48, 48, CV_32SC2, cv::Scalar(-1, -1)) {
    Rng rng(5);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) a.at<cv::Vec3b>(y, x) = cv::Vec3b::all(uchar(rng.below(256)));
    cv::GaussianBlur(a, b, cv::Size(0, 0), 1.0);
    cv::circle(mask, {24, 24}, 14, cv::Scalar(255), cv::FILLED);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x)
        if (mask.at<uchar>(y, x)) source.at<cv::Vec2i>(y, x) = {x / 2, y};
    write_image(dir.file("a.png"), a);
    write_image(dir.file("b.png"), b);
    write_image(dir.file("mask.png"), mask);
    save_source_map(dir.file("source.png"), source);
  }
  std::string f(const char* name) const { return dir.file(name); }
};

TEST(ImgDiff, JsonMatchesTheLibrary) {
  const Files fs;
  const CliRun r = run(fs.f("a.png") + " " + fs.f("b.png") + " --mask " + fs.f("mask.png") + " --band 4 --source " +
                    fs.f("source.png") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Scores s = compare(fs.a, fs.b, gbuffer_from_mask(fs.mask, 4), fs.source, cv::Mat());
  EXPECT_EQ(j["object"]["pixels"].get<std::int64_t>(), s.object.pixels);
  EXPECT_NEAR(j["object"]["psnr"].get<double>(), s.object.psnr, 1e-9);
  EXPECT_NEAR(j["band"]["ssim"].get<double>(), s.band.ssim, 1e-9);
  EXPECT_NEAR(j["object"]["patch_distance"].get<double>(), s.object.patch_distance, 1e-9);
  EXPECT_NEAR(j["object"]["source"]["mean_run_length"].get<double>(), s.object.source->mean_run_length, 1e-9);
  EXPECT_TRUE(j["object"]["source"]["atlas_share"].is_null());  // no --atlas
}

TEST(ImgDiff, TablePrintsEveryMeasure) {
  const Files fs;
  const CliRun r = run(fs.f("a.png") + " " + fs.f("b.png") + " --mask " + fs.f("mask.png"));
  ASSERT_EQ(r.code, 0);
  for (const char* name : {"tone_error", "band_energy_distance", "orientation_distance", "patch_distance", "psnr", "ssim"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
  EXPECT_EQ(r.out.find("seam_contrast"), std::string::npos);  // no source map given
}

TEST(ImgDiff, ExitCodes) {
  const Files fs;
  // The shared table (ss/core/exit_codes.hpp): 2 bad flags, 3 bad input file.
  EXPECT_EQ(run(fs.f("a.png") + " " + fs.f("missing.png") + " --mask " + fs.f("mask.png")).code, ss::exit_code::bad_input);
  EXPECT_EQ(run(fs.f("a.png") + " " + fs.f("b.png")).code, ss::exit_code::usage);  // --mask is required
  EXPECT_EQ(run(fs.f("a.png") + " " + fs.f("b.png") + " --mask " + fs.f("mask.png") + " --patch 4").code, ss::exit_code::usage);
  write_image(fs.f("small.png"), cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)));
  EXPECT_EQ(run(fs.f("a.png") + " " + fs.f("small.png") + " --mask " + fs.f("mask.png")).code, ss::exit_code::bad_input);
}

// Both spellings of a measure's flag reach it: the JSON equals the library's at those options.
TEST(ImgDiff, FlagsInKebabAndSnakeCaseSetTheSameOptions) {
  const Files fs;
  const std::string base = fs.f("a.png") + " " + fs.f("b.png") + " --mask " + fs.f("mask.png") + " --json";
  const CliRun kebab = run(base + " --tone-sigma 3 --max-patches 64 --ssim-sigma 2 --orientation-bins 6");
  const CliRun snake = run(base + " --tone_sigma 3 --max_patches 64 --ssim_sigma 2 --orientation_bins 6");
  ASSERT_EQ(kebab.code, 0);
  ASSERT_EQ(snake.code, 0);
  EXPECT_EQ(kebab.out, snake.out);
  CompareOptions o;
  o.tone.sigma = 3;
  o.patches.max_patches = 64;
  o.ssim.sigma = 2;
  o.texture.orientation_bins = 6;
  const Scores s = compare(fs.a, fs.b, gbuffer_from_mask(fs.mask, ss::kDefaultBand), o);
  const nlohmann::json j = nlohmann::json::parse(kebab.out);
  EXPECT_NEAR(j["object"]["tone_error"].get<double>(), s.object.tone_error, 1e-9);
  EXPECT_NEAR(j["object"]["ssim"].get<double>(), s.object.ssim, 1e-9);
  EXPECT_NEAR(j["object"]["orientation_distance"].get<double>(), s.object.orientation_distance, 1e-9);
  // A misspelt flag and a value of the wrong type are usage errors.
  EXPECT_EQ(run(base + " --max-patchs 64").code, ss::exit_code::usage);
  EXPECT_EQ(run(base + " --max-patches many").code, ss::exit_code::usage);
}

}  // namespace
}  // namespace ss::metrics
