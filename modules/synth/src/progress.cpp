#include "progress.hpp"

#include <climits>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>  // _mm_pause
#endif

#ifdef __linux__
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace ss::synth::detail {
namespace {

// About 256 pauses before a sleep: longer spins hold the core that the thread waited on needs when
// both share one (docs/results.md: 4096 made the two-thread sweep 2.5x slower on a busy machine).
constexpr int kSpins = 256;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Sleep while `word` holds `v` (or until woken); wake every thread sleeping on `word`. Linux
// futexes; elsewhere a yield (the caller's loop then spins through the scheduler).
void sleep_while(std::atomic<int>& word, int v) {
#ifdef __linux__
  static_assert(sizeof(std::atomic<int>) == sizeof(int));
  syscall(SYS_futex, reinterpret_cast<int*>(&word), FUTEX_WAIT_PRIVATE, v, nullptr, nullptr, 0);
#else
  (void)word;
  (void)v;
  std::this_thread::yield();
#endif
}
void wake_all([[maybe_unused]] std::atomic<int>& word) {
#ifdef __linux__
  syscall(SYS_futex, reinterpret_cast<int*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#endif
}

}  // namespace

// A sleeper reads `wakes_` before it asks for a wake-up, so a wake-up that clears its request
// (another sleeper's lower count reached) also changes the word it sleeps on: it never sleeps
// unasked. Its request is made before it reads the count, and publish() stores the count before it
// reads the requests, so one of the two sees the other.
std::size_t Progress::wait_slowly(std::size_t need, std::size_t later) {
  std::size_t v = done_.load(std::memory_order_acquire);
  for (int spins = 0; v < need && spins < kSpins; ++spins) {
    cpu_relax();
    v = done_.load(std::memory_order_acquire);
  }
  if (v >= need) return v;
  for (;;) {
    const int wakes = wakes_.load(std::memory_order_seq_cst);
    std::size_t at = wake_at_.load(std::memory_order_seq_cst);
    while (later < at && !wake_at_.compare_exchange_weak(at, later, std::memory_order_seq_cst)) {
    }
    v = done_.load(std::memory_order_seq_cst);
    if (v >= later) return v;
    sleep_while(wakes_, wakes);
  }
}

void Progress::wake_sleepers() {
  wake_at_.store(kNobody, std::memory_order_seq_cst);
  wakes_.fetch_add(1, std::memory_order_seq_cst);
  wake_all(wakes_);
}

}  // namespace ss::synth::detail
