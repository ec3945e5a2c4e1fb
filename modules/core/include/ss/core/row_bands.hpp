// Work over a range of indices (an image's rows, a list's items) split into contiguous bands, one
// per thread: for work whose indices are independent, so that the result is the same bytes at any
// thread count; and threads started together, the caller one of them. Every function
// of the library that runs on several threads takes the caller's count (an options struct's
// `threads`): 1 runs it on the calling thread alone, n on at most n threads at once, the caller one
// of them. Work that could run beside the caller's (a load ahead of its use, a pipeline's next
// stage) is started by launch_policy: on a thread of its own only when the count is above 1.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <future>
#include <thread>
#include <vector>

#include "ss/core/check.hpp"

namespace ss {

// A `threads` field or argument as a count: 0 = the machine's cores (1 when it cannot tell).
// Throws std::invalid_argument for a negative count.
inline int thread_count(int threads) {
  check_arg(threads >= 0, "threads", threads, "0 (all cores) or more");
  if (threads > 0) return threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(cores);
}

// How work that could run beside the caller's is started with std::async under `threads`: on a
// thread of its own (async) when thread_count(threads) > 1, else on the calling thread when its
// result is asked for (deferred), so that 1 starts no thread. Either way the work and its results
// are the same; only when it runs differs. Throws std::invalid_argument for a negative count.
inline std::launch launch_policy(int threads) {
  return thread_count(threads) > 1 ? std::launch::async : std::launch::deferred;
}

// Calls f(t) for t = 0 .. n - 1, each on a thread of its own, t = 0 on the calling thread (n = 1:
// f runs there alone, no thread is started), and returns when all have returned. An exception from
// any is rethrown here once every one has returned (the lowest t's, when several throw); the
// others run to their end, so work whose threads wait on each other must release the waiters of
// one that throws (the synthesis's wavefront and band schedule do). When a thread cannot be
// started (std::system_error), no f runs and that error is thrown here once the started ones have
// returned: they wait until every thread has started, since an f could wait on one that never ran.
template <class F>
void on_threads(int n, F&& f) {
  n = std::max(1, n);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  enum Gate : int { kClosed, kGo, kGiveUp };
  std::atomic<int> gate{n > 1 ? kClosed : kGo};
  const auto run = [&f, &errors, &gate](int t) {
    gate.wait(kClosed);
    if (gate.load() == kGiveUp) return;
    try {
      f(t);
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> others;
  others.reserve(static_cast<std::size_t>(n - 1));
  const auto open = [&gate](int to) {
    gate.store(to);
    gate.notify_all();
  };
  try {
    for (int t = 1; t < n; ++t) others.emplace_back(run, t);
  } catch (...) {
    open(kGiveUp);
    for (std::thread& th : others) th.join();
    throw;
  }
  open(kGo);
  run(0);
  for (std::thread& th : others) th.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// Calls f(band, first, end) for bands 0 .. n - 1 of the indices [0, count) (an image's rows, a
// list's items), n = thread_count(threads) (fewer when the indices are fewer), on on_threads: band 0
// on the calling thread, and returns when all are done; an exception in any band is rethrown here
// once every band has finished (the lowest band's, when several throw).
template <class F>
void for_index_bands(int count, int threads, F&& f) {
  const int n = std::clamp(thread_count(threads), 1, std::max(1, count));
  on_threads(n, [&f, count, n](int t) {
    f(t, static_cast<int>(static_cast<long>(count) * t / n), static_cast<int>(static_cast<long>(count) * (t + 1) / n));
  });
}

}  // namespace ss
