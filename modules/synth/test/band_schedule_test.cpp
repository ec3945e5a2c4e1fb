// The silhouette pass's schedule (band_schedule.hpp) against the pass on one thread: a pass over a
// ring band in distance order, ties in scan-line order (as the band's), in which every pixel
// writes a mix of all it reads (the values within reach of it, as drawn so far) and its index, so
// that any read out of order changes what it writes and everything after it. On real threads and
// in the schedule's most disordered order (SS_SYNTH_WAVEFRONT=lockstep), at several reaches and
// thread counts; and the same pass without the waits (each thread's pixels one thread after the
// other) must differ, or the case would not test the waits.
#include "../src/band_schedule.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "ss/core/cancel.hpp"

namespace ss::synth {
namespace {

using detail::BandSchedule;
using testing::ScopedEnv;

// The pixels of two rings (an outline and a hole's), nearest the circles first, ties in scan-line order.
std::vector<cv::Point> ring_band(int W, int H) {
  std::vector<std::pair<double, cv::Point>> d;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const double outer = std::hypot(x - 0.45 * W, y - 0.5 * H) - 0.35 * H;
      const double inner = 0.12 * H - std::hypot(x - 0.6 * W, y - 0.45 * H);
      const double e = std::min(std::abs(outer), std::abs(inner));
      if (e < 4) d.push_back({std::floor(e * 4) / 4, {x, y}});
    }
  }
  std::stable_sort(d.begin(), d.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<cv::Point> band;
  for (const auto& p : d) band.push_back(p.second);
  return band;
}

// Pixel i of the pass: a mix of the values within reach (row-major) and i.
void draw(cv::Mat& v, const std::vector<cv::Point>& band, std::size_t i, int rx, int ry) {
  const cv::Point q = band[i];
  std::uint64_t h = 1469598103934665603ull ^ i;
  for (int y = std::max(0, q.y - ry); y <= std::min(v.rows - 1, q.y + ry); ++y) {
    for (int x = std::max(0, q.x - rx); x <= std::min(v.cols - 1, q.x + rx); ++x) {
      h = (h ^ v.at<std::uint32_t>(y, x)) * 1099511628211ull;
    }
  }
  v.at<std::uint32_t>(q) = static_cast<std::uint32_t>(h >> 17);
}

TEST(BandSchedule, GivesTheOneThreadPassAtAnyThreadCount) {
  const int W = 90, H = 70;
  const std::vector<cv::Point> band = ring_band(W, H);
  ASSERT_GT(band.size(), 1000u);
  const cv::Mat start(H, W, CV_32SC1, cv::Scalar(7));
  for (const auto& [rx, ry] : {std::pair{5, 2}, std::pair{1, 1}, std::pair{2, 5}}) {
    cv::Mat one = start.clone();
    for (std::size_t i = 0; i < band.size(); ++i) draw(one, band, i, rx, ry);
    for (int threads : {2, 3, 5}) {
      const BandSchedule schedule(band, rx, ry, threads);
      ASSERT_EQ(schedule.threads(), threads);
      const std::string what = "reach " + std::to_string(rx) + " x " + std::to_string(ry) + ", " + std::to_string(threads) + " threads";
      std::vector<std::vector<std::size_t>> mine(static_cast<std::size_t>(threads));  // each thread's pixels
      {
        const ScopedEnv lockstep("SS_SYNTH_WAVEFRONT", "lockstep");
        cv::Mat many = start.clone();
        schedule.run([&](int t, std::size_t i) {
          mine[static_cast<std::size_t>(t)].push_back(i);
          draw(many, band, i, rx, ry);
        });
        EXPECT_EQ(cv::norm(one, many, cv::NORM_INF), 0.0) << what << ", lockstep";
      }
      // Without the waits: each thread's pixels in order, the last thread's first.
      cv::Mat unordered = start.clone();
      for (int t = threads - 1; t >= 0; --t) {
        auto& list = mine[static_cast<std::size_t>(t)];
        std::sort(list.begin(), list.end());
        for (std::size_t i : list) draw(unordered, band, i, rx, ry);
      }
      EXPECT_GT(cv::norm(one, unordered, cv::NORM_INF), 0.0) << what << ": the waits matter here";
      for (int round = 0; round < 3; ++round) {
        const ScopedEnv threaded("SS_SYNTH_WAVEFRONT", "threads");
        cv::Mat many = start.clone();
        schedule.run([&](int, std::size_t i) { draw(many, band, i, rx, ry); });
        EXPECT_EQ(cv::norm(one, many, cv::NORM_INF), 0.0) << what << ", on threads";
      }
    }
  }
}

TEST(BandSchedule, StopsWhenCancelled) {
  const std::vector<cv::Point> band = ring_band(60, 50);
  for (const char* schedule : {"threads", "lockstep"}) {
    const ScopedEnv env("SS_SYNTH_WAVEFRONT", schedule);
    for (int threads : {1, 2, 3}) {
      const BandSchedule s(band, 5, 2, threads);
      ss::request_cancel();
      EXPECT_THROW(s.run([](int, std::size_t) {}), ss::Cancelled) << schedule << ", " << threads;
      ss::cancel_flag().store(false);
      std::atomic<std::size_t> drawn{0};
      s.run([&](int, std::size_t) { ++drawn; });
      EXPECT_EQ(drawn.load(), band.size()) << schedule << ", " << threads;
    }
  }
}

// Cancelled while drawing (a quarter of the band drawn): the threads stop where they check, the
// ones waiting on a stopped thread are released, and the run throws; nothing hangs.
TEST(BandSchedule, StopsWhenCancelledWhileDrawing) {
  const std::vector<cv::Point> band = ring_band(600, 500);
  for (const char* schedule : {"threads", "lockstep"}) {
    const ScopedEnv env("SS_SYNTH_WAVEFRONT", schedule);
    for (int threads : {2, 3}) {
      const BandSchedule s(band, 5, 2, threads);
      std::atomic<std::size_t> drawn{0};
      EXPECT_THROW(s.run([&](int, std::size_t) {
        if (++drawn == band.size() / 4) ss::request_cancel();
      }),
                   ss::Cancelled)
          << schedule << ", " << threads;
      ss::cancel_flag().store(false);
      EXPECT_LT(drawn.load(), band.size()) << schedule << ", " << threads;
    }
  }
}

// A draw that throws (each thread in turn, halfway through its pixels, where the others wait on
// it): the exception reaches the caller once every thread has stopped, the threads waiting on the
// thrower are released, and nothing hangs (the test has a time limit: modules/synth/CMakeLists.txt).
TEST(BandSchedule, CarriesADrawsExceptionToTheCaller) {
  const std::vector<cv::Point> band = ring_band(600, 500);
  for (const char* schedule : {"threads", "lockstep"}) {
    const ScopedEnv env("SS_SYNTH_WAVEFRONT", schedule);
    for (int threads : {1, 2, 3}) {
      const BandSchedule s(band, 5, 2, threads);
      ASSERT_EQ(s.threads(), threads);
      for (int thrower = 0; thrower < threads; ++thrower) {
        const std::string what = std::string(schedule) + ", " + std::to_string(threads) + " threads, thread " +
                                 std::to_string(thrower) + " throws";
        std::vector<std::size_t> mine(static_cast<std::size_t>(threads), 0);  // each thread's pixels drawn
        std::atomic<std::size_t> drawn{0};
        std::size_t thrown = band.size();
        try {
          s.run([&](int t, std::size_t i) {
            if (t == thrower && ++mine[static_cast<std::size_t>(t)] == band.size() / threads / 2) {
              thrown = i;
              throw std::runtime_error("pixel " + std::to_string(i) + " on thread " + std::to_string(t));
            }
            ++drawn;
          });
          ADD_FAILURE() << what << ": nothing thrown";
        } catch (const std::runtime_error& e) {
          EXPECT_EQ(std::string(e.what()), "pixel " + std::to_string(thrown) + " on thread " + std::to_string(thrower)) << what;
        }
        EXPECT_LT(drawn.load(), band.size()) << what;
        drawn = 0;  // the next run draws the whole band
        s.run([&](int, std::size_t) { ++drawn; });
        EXPECT_EQ(drawn.load(), band.size()) << what;
      }
    }
  }
}

TEST(BandSchedule, OneThreadWhenTheBandIsNarrowerThanTheThreads) {
  const std::vector<cv::Point> column = {{0, 0}, {0, 1}, {0, 2}};
  EXPECT_EQ(BandSchedule(column, 5, 2, 4).threads(), 1);
  EXPECT_EQ(BandSchedule({}, 5, 2, 2).threads(), 1);
}

}  // namespace
}  // namespace ss::synth
