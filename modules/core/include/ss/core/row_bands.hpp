// Work over an image's rows split into contiguous bands, one per thread: for per-row work whose
// rows are independent, so that the result is the same bytes at any thread count.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace ss {

// Calls f(band, first_row, end_row) for bands 0 .. n - 1 of [0, rows), n = `threads` (fewer when
// rows are fewer), band 0 on the calling thread, and returns when all are done. An exception in a band other than
// the first ends the program (std::thread): f must not throw there.
template <class F>
void for_row_bands(int rows, int threads, F&& f) {
  const int n = std::clamp(threads, 1, std::max(1, rows));
  std::vector<std::thread> others;
  others.reserve(static_cast<std::size_t>(n - 1));
  for (int t = 1; t < n; ++t) {
    others.emplace_back([&f, rows, n, t] {
      f(t, static_cast<int>(static_cast<long>(rows) * t / n), static_cast<int>(static_cast<long>(rows) * (t + 1) / n));
    });
  }
  f(0, 0, static_cast<int>(static_cast<long>(rows) / n));
  for (std::thread& th : others) th.join();
}

}  // namespace ss
