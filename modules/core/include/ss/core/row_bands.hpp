// Work over an image's rows split into contiguous bands, one per thread: for per-row work whose
// rows are independent, so that the result is the same bytes at any thread count. Every function
// of the library that runs on several threads takes the caller's count (an options struct's
// `threads`): 1 runs it on the calling thread alone, n on at most n threads at once, the caller one
// of them. Work that could run beside the caller's (a load ahead of its use, a pipeline's next
// stage) is started by launch_policy: on a thread of its own only when the count is above 1.
#pragma once

#include <algorithm>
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

// Calls f(band, first_row, end_row) for bands 0 .. n - 1 of [0, rows), n = thread_count(threads)
// (fewer when rows are fewer), band 0 on the calling thread (n = 1: f runs there alone, no thread is
// started), and returns when all are done. An exception in any band is rethrown here once every
// band has finished (the lowest band's, when several throw); the other bands run to their end.
template <class F>
void for_row_bands(int rows, int threads, F&& f) {
  const int n = std::clamp(thread_count(threads), 1, std::max(1, rows));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  const auto band = [&f, &errors, rows, n](int t) {
    try {
      f(t, static_cast<int>(static_cast<long>(rows) * t / n), static_cast<int>(static_cast<long>(rows) * (t + 1) / n));
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> others;
  others.reserve(static_cast<std::size_t>(n - 1));
  for (int t = 1; t < n; ++t) others.emplace_back(band, t);
  band(0);
  for (std::thread& th : others) th.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace ss
