#include "wavefront.hpp"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdlib>
#include <string_view>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>  // _mm_pause
#define SS_WAVEFRONT_X86 1
#endif

#ifdef __linux__
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "ss/core/cancel.hpp"

namespace ss::synth::detail {
namespace {

inline void cpu_relax() {
#ifdef SS_WAVEFRONT_X86
  _mm_pause();
#endif
}

// Sleep while `a` holds `v` (or until woken); wake every thread sleeping on `a`. Linux futexes;
// elsewhere a yield.
void sleep_while(std::atomic<int>& a, int v) {
#ifdef __linux__
  static_assert(sizeof(std::atomic<int>) == sizeof(int));
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAIT_PRIVATE, v, nullptr, nullptr, 0);
#else
  (void)a;
  (void)v;
  std::this_thread::yield();
#endif
}
void wake_all([[maybe_unused]] std::atomic<int>& a) {
#ifdef __linux__
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#endif
}

// To keep the threads from fighting over cache lines, each row's progress counter has a line of
// its own and is published every kStep columns, and a row waits until the row above is kLag
// columns further ahead than it must be (so that it reads output lines the other thread has
// finished writing). A waiting thread spins briefly, then sleeps until the row above publishes (so
// that on a busy machine it gives its core away instead of spinning).
constexpr int kStep = 16, kLag = 32, kSpins = 256, kWakeAhead = 128;

struct alignas(64) Progress {
  std::atomic<int> x{0};              // columns finished
  std::atomic<int> wake_at{INT_MAX};  // the sleeping reader's wake-up column, if any
  void publish(int v) {
    x.store(v, std::memory_order_seq_cst);
    if (v >= wake_at.load(std::memory_order_seq_cst) && wake_at.exchange(INT_MAX) != INT_MAX) wake_all(x);
  }
  // Returns once x >= need (the reader of the row below is the only one who waits on x). Spins
  // briefly; then sleeps until x reaches `later` >= need, so that a thread that fell asleep on a
  // busy machine wakes with a batch of work instead of once per published step.
  int wait_for(int need, int later) {
    int v = x.load(std::memory_order_acquire);
    for (int spins = 0; v < need && spins < kSpins; ++spins) {
      cpu_relax();
      v = x.load(std::memory_order_acquire);
    }
    if (v >= need) return v;
    wake_at.store(later, std::memory_order_seq_cst);
    for (v = x.load(std::memory_order_seq_cst); v < later; v = x.load(std::memory_order_seq_cst)) {
      sleep_while(x, v);
    }
    return v;  // publish() has reset wake_at
  }
};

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
  std::atomic<bool> stop{false};
  auto worker = [&](int t) {
    for (int y = t; y < H; y += T) {
      Progress& mine = done[static_cast<std::size_t>(y)];
      if (cancelled()) stop.store(true);
      if (stop.load(std::memory_order_relaxed)) {
        mine.publish(W);  // release the row below (its work is discarded)
        return;
      }
      int above = y == 0 ? W : 0;
      for (int x0 = 0; x0 < W; x0 += kStep) {
        const int x1 = std::min(W, x0 + kStep);
        // Columns x0 .. x1-1 need the row above finished up to x1 - 1 + reach; ask for kLag more.
        const int need = std::min(W, x1 + reach + kLag);
        if (above < need) above = done[static_cast<std::size_t>(y - 1)].wait_for(need, std::min(W, need + kWakeAhead));
        draw(t, y, x0, x1);
        mine.publish(x1);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < T; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  if (stop.load()) throw Cancelled();
}

}  // namespace ss::synth::detail
