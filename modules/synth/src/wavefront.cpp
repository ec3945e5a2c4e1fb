#include "wavefront.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "progress.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/row_bands.hpp"

namespace ss::synth::detail {
namespace {

// To keep the threads from fighting over cache lines, each row's progress is published every kStep
// columns, and a row waits until the row above is kLag columns further ahead than it must be (so
// that it reads output lines the other thread has finished writing); a row that falls asleep
// waiting wakes when the row above is kWakeAhead columns further still.
constexpr int kStep = 16, kLag = 32, kWakeAhead = 128;

// The tightest order the wavefront allows, on one thread: in rounds, every row in flight (thread
// t draws rows t, t + T, ..., one after the other) draws its next column if the row above has
// finished that column + reach.
void lockstep(int W, int H, int reach, int T, const std::function<void(int thread, int y, int x0, int x1)>& draw) {
  std::vector<int> at(static_cast<std::size_t>(H), 0);
  for (int finished = 0; finished < H;) {
    throw_if_cancelled();
    for (int y = 0; y < H; ++y) {
      int& x = at[static_cast<std::size_t>(y)];
      if (x == W || (y >= T && at[static_cast<std::size_t>(y - T)] < W)) continue;
      if (y > 0 && at[static_cast<std::size_t>(y - 1)] < std::min(W, x + 1 + reach)) continue;
      draw(y % T, y, x, x + 1);
      finished += ++x == W ? 1 : 0;
    }
  }
}

}  // namespace

bool lockstep_asked() {
  const char* v = std::getenv("SS_SYNTH_WAVEFRONT");
  return v && std::string_view(v) == "lockstep";
}

void scanline_wavefront(int W, int H, int reach, int T,
                        const std::function<void(int thread, int y, int x0, int x1)>& draw) {
  if (lockstep_asked()) return lockstep(W, H, reach, T, draw);
  std::vector<Progress> done(static_cast<std::size_t>(H));
  const auto columns = [](int x) { return static_cast<std::size_t>(x); };
  // Set when cancellation is asked or a draw throws: every thread then stops at its next row, or
  // at its next wait. A thread stops only at a row it publishes as finished, so the row below it
  // never waits on a row that nobody draws (the rows after a stopped one are waited on only by rows
  // that see the stop). A stopped row is not finished: the row below, released, stops at once, or
  // it would read rows above the stopped one that their thread may still be writing.
  std::atomic<bool> stop{false};
  on_threads(T, [&](int t) {
    for (int y = t; y < H; y += T) {
      Progress& mine = done[static_cast<std::size_t>(y)];
      if (cancelled()) stop.store(true);
      if (stop.load(std::memory_order_acquire)) {
        mine.publish(columns(W));  // release the row below (its work is discarded)
        return;
      }
      try {
        int above = y == 0 ? W : 0;
        for (int x0 = 0; x0 < W; x0 += kStep) {
          const int x1 = std::min(W, x0 + kStep);
          // Columns x0 .. x1-1 need the row above finished up to x1 - 1 + reach; ask for kLag more.
          const int need = std::min(W, x1 + reach + kLag);
          if (above < need) {
            Progress& row_above = done[static_cast<std::size_t>(y - 1)];
            above = static_cast<int>(row_above.wait_for(columns(need), columns(std::min(W, need + kWakeAhead))));
            if (stop.load(std::memory_order_acquire)) break;  // the row above may have stopped
          }
          draw(t, y, x0, x1);
          mine.publish(columns(x1));
        }
        if (stop.load(std::memory_order_acquire)) mine.publish(columns(W));  // stopped in the row
      } catch (...) {
        stop.store(true);
        mine.publish(columns(W));
        throw;  // on_threads carries it to the caller once every thread has stopped
      }
    }
  });
  if (stop.load()) throw Cancelled();
}

}  // namespace ss::synth::detail
