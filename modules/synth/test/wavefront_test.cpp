// The scan-line wavefront (wavefront.hpp) when a draw throws: the exception reaches the caller once
// every thread has stopped, the rows waiting on the thrower's are released, and nothing hangs (the
// test has a time limit: modules/synth/CMakeLists.txt). Each thread throws in turn, mid-row, where
// the next thread's row waits on it; on real threads and in the lockstep order.
#include "../src/wavefront.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixtures.hpp"

namespace ss::synth {
namespace {

using testing::ScopedEnv;

TEST(Wavefront, CarriesADrawsExceptionToTheCaller) {
  const int W = 300, H = 12, reach = 5;  // rows much longer than the wavefront's step and lag
  for (const char* schedule : {"threads", "lockstep"}) {
    const ScopedEnv env("SS_SYNTH_WAVEFRONT", schedule);
    for (int threads : {1, 2, 3}) {
      for (int thrower = 0; thrower < threads; ++thrower) {
        const std::string what = std::string(schedule) + ", " + std::to_string(threads) + " threads, thread " +
                                 std::to_string(thrower) + " throws";
        const int row = thrower + threads;  // the thrower's second row
        std::vector<std::atomic<int>> columns(H);
        try {
          detail::scanline_wavefront(W, H, reach, threads, [&](int t, int y, int x0, int x1) {
            if (t == thrower && y == row && x0 <= W / 2 && W / 2 < x1) {
              throw std::runtime_error("row " + std::to_string(y) + " on thread " + std::to_string(t));
            }
            columns[static_cast<std::size_t>(y)] += x1 - x0;
          });
          ADD_FAILURE() << what << ": nothing thrown";
        } catch (const std::runtime_error& e) {
          EXPECT_EQ(std::string(e.what()), "row " + std::to_string(row) + " on thread " + std::to_string(thrower)) << what;
        }
        // The thrower's row and the rows below it that were under way stop short (each needs the
        // row above whole: released by the stop, it must not go on reading rows still being drawn);
        // the rows past them are not started.
        for (int y = row; y < H; ++y) {
          const int n = columns[static_cast<std::size_t>(y)].load();
          if (y < row + threads) {
            EXPECT_LT(n, W) << what << ", row " << y;
          } else {
            EXPECT_EQ(n, 0) << what << ", row " << y;
          }
        }
        // The next call runs whole.
        std::atomic<int> drawn{0};
        detail::scanline_wavefront(W, H, reach, threads, [&](int, int, int x0, int x1) { drawn += x1 - x0; });
        EXPECT_EQ(drawn.load(), W * H) << what;
      }
    }
  }
}

}  // namespace
}  // namespace ss::synth
