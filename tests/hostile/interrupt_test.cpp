// SIGINT and SIGTERM sent to running programs (hostile.hpp): a prompt exit with code 5, no output
// and no temporary left behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hostile.hpp"
#include "ss/core/core.hpp"
#include "ss/core/exit_codes.hpp"

namespace {

using namespace ss::testing::hostile;
using ss::testing::TempDir;

// SIGINT / SIGTERM to a running job: a prompt exit with code 5, no output, no temporary.
class Interrupt : public ::testing::TestWithParam<int> {};

// Waits (up to 30 s) until the process catches `sig` (its SigCgt mask in /proc), so that a slow
// start on a loaded machine (loading the shared libraries, before main) is not mistaken for a
// missing handler. False if the process ended or never installed one.
bool wait_until_catching(pid_t pid, int sig) {
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("SigCgt:", 0) != 0) continue;
      const std::uint64_t mask = std::stoull(line.substr(7), nullptr, 16);
      if (mask & (std::uint64_t{1} << (sig - 1))) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST_P(Interrupt, AnalogyRenderStopsPromptlyAndWritesNothing) {
  TempDir dir;
  const Good good = make_good(dir);
  // A big enough job to be running when the signal comes: 1600 x 1600 with many passes.
  const int n = 1600;
  cv::Mat normals(n, n, CV_32FC3, cv::Scalar(0, 0, 0)), mask(n, n, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double X = (x - n / 2.0) / (0.45 * n), Y = -(y - n / 2.0) / (0.45 * n), rr = X * X + Y * Y;
      if (rr >= 1) continue;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(float(X), float(Y), float(std::sqrt(1 - rr)));
      mask.at<uchar>(y, x) = 255;
    }
  const std::string nm = dir.file("big_normals.png"), mk = dir.file("big_mask.png");
  ss::write_image(nm, ss::encode_normals(ss::gbuffer_from_normals(normals, mask, 4), CV_16U));
  ss::write_image(mk, mask);
  const std::string out = dir.file("big.png"), err = dir.file("stderr.txt");
  const auto t0 = Clock::now();
  const pid_t pid = spawn({ANALOGY_RENDER, "--style", good.atlas, "--normals", nm, "--mask", mk, "--out", out,
                           "--passes", "50", "--threads", "2", "--stats", dir.file("stats.json")},
                          err);
  ASSERT_TRUE(wait_until_catching(pid, GetParam())) << "analogy_render never installed its handler";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the job ended before the signal: make it bigger";
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const auto t_signal = Clock::now();
  const Outcome o = wait_for(pid, err, 60, t0);
  const double after = std::chrono::duration<double>(Clock::now() - t_signal).count();
  EXPECT_LT(after, 3.0) << "exit took " << after << " s after the signal";
  EXPECT_TRUE(o.exited) << "signal " << o.signal;
  EXPECT_EQ(o.code, 5) << o.err;
  EXPECT_EQ(o.err, "analogy_render: interrupted\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir.file("stats.json")));
  EXPECT_EQ(ss::testing::count_temporaries(dir.path()), 0);
}

#ifdef SS_APP_HAS_MESH
// A batch interrupted between renders: the renders finished stay whole, the one under way leaves
// no output and no temporary, and no manifest is written.
TEST_P(Interrupt, AnalogyRenderBatchLeavesNoPartialFile) {
  TempDir dir;
  const Good good = make_good(dir);
  const std::string bunny = std::string(SS_SOURCE_DIR) + "/data/meshes/bunny.obj";
  std::filesystem::create_directories(dir.file("out"));
  const std::string err = dir.file("stderr.txt"), manifest = dir.file("out/manifest.json");
  const int views = 12;
  std::string azimuths;
  for (int k = 0; k < views; ++k) azimuths += (k ? "," : "") + std::to_string(k * 30);
  const auto t0 = Clock::now();
  const pid_t pid = spawn({ANALOGY_RENDER, "--style", good.atlas, "--mesh", bunny, "--width", "700", "--height", "700",
                           "--azimuth", azimuths, "--passes", "4", "--out", dir.file("out/{azimuth}.png"), "--stats",
                           dir.file("out/{azimuth}.json"), "--manifest", manifest},
                          err);
  ASSERT_TRUE(wait_until_catching(pid, GetParam())) << "analogy_render never installed its handler";
  // Wait for the first render to be written, then interrupt the ones after it.
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  while (!std::filesystem::exists(dir.file("out/0.json")) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(std::filesystem::exists(dir.file("out/0.json"))) << "the first render never finished";
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the batch ended before the signal: make it bigger";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the next render
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const auto t_signal = Clock::now();
  const Outcome o = wait_for(pid, err, 60, t0);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t_signal).count(), 3.0);
  EXPECT_TRUE(o.exited) << "signal " << o.signal;
  EXPECT_EQ(o.code, ss::exit_code::interrupted) << o.err;
  EXPECT_EQ(o.err, "analogy_render: interrupted\n");
  EXPECT_FALSE(std::filesystem::exists(manifest));
  EXPECT_EQ(ss::testing::count_temporaries(dir.file("out")), 0);
  // Every image there is whole; the batch did not finish.
  int images = 0;
  for (int k = 0; k < views; ++k) {
    const std::string png = dir.file("out/" + std::to_string(k * 30) + ".png");
    if (!std::filesystem::exists(png)) continue;
    ++images;
    const cv::Mat m = cv::imread(png, cv::IMREAD_UNCHANGED);
    EXPECT_EQ(m.size(), cv::Size(700, 700)) << png;
  }
  for (int k = 0; k < views; ++k) {  // a render's stats only after its image
    if (std::filesystem::exists(dir.file("out/" + std::to_string(k * 30) + ".json"))) {
      EXPECT_TRUE(std::filesystem::exists(dir.file("out/" + std::to_string(k * 30) + ".png"))) << k;
    }
  }
  EXPECT_GE(images, 1);
  EXPECT_LT(images, views);
}
#endif

#ifdef SPHERE_CALIBRATE
TEST_P(Interrupt, SphereCalibrateStopsPromptlyAndWritesNothing) {
  TempDir dir;
  // A large scan of a drawn sphere: its calibration runs for seconds (about 5 s on the 2-core
  // box), far past the signal sent 0.3 s after the handler is in place.
  const int n = 6000;
  cv::Mat scan(n, n, CV_8UC3, cv::Scalar(236, 232, 224));
  cv::circle(scan, {n / 2, n / 2}, n / 3, cv::Scalar(120, 120, 120), cv::FILLED);
  cv::circle(scan, {n / 2, n / 2}, n / 3, cv::Scalar(30, 30, 30), 6);
  const std::string path = dir.file("scan.png"), err = dir.file("stderr.txt"), atlas = dir.file("atlas.json");
  ss::write_image(path, scan);
  const auto t0 = Clock::now();
  const pid_t pid = spawn({SPHERE_CALIBRATE, path, "--out", atlas, "--overlay", dir.file("overlay.png")}, err);
  ASSERT_TRUE(wait_until_catching(pid, GetParam())) << "sphere_calibrate never installed its handler";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the calibration ended before the signal: make the scan bigger";
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  const auto t_signal = Clock::now();
  const Outcome o = wait_for(pid, err, 60, t0);
  const double after = std::chrono::duration<double>(Clock::now() - t_signal).count();
  EXPECT_LT(after, 3.0);
  EXPECT_TRUE(o.exited) << "signal " << o.signal;
  EXPECT_EQ(o.code, 5) << o.err;
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_FALSE(std::filesystem::exists(atlas));
  EXPECT_FALSE(std::filesystem::exists(dir.file("atlas.png")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("overlay.png")));
  EXPECT_EQ(ss::testing::count_temporaries(dir.path()), 0);
}
#endif

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM"); });

}  // namespace
