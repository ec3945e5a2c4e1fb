#include "band_schedule.hpp"

#include <algorithm>
#include <atomic>

#include "progress.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/row_bands.hpp"
#include "wavefront.hpp"

namespace ss::synth::detail {

BandSchedule::BandSchedule(const std::vector<cv::Point>& order, int reach_x, int reach_y, int threads)
    : size_(order.size()) {
  int width = 1, height = 1;
  for (const cv::Point& p : order) {
    width = std::max(width, p.x + 1);
    height = std::max(height, p.y + 1);
  }
  const int T = std::clamp(threads, 1, width);
  pixels_.resize(static_cast<std::size_t>(T));
  waits_.resize(static_cast<std::size_t>(T));
  announced_.resize(static_cast<std::size_t>(T));
  // Thread t takes the columns from the (t / T)-th quantile of the pixels' columns on.
  std::vector<std::size_t> per_column(static_cast<std::size_t>(width), 0);
  for (const cv::Point& p : order) ++per_column[static_cast<std::size_t>(p.x)];
  std::vector<int> column_thread(static_cast<std::size_t>(width));
  std::size_t before = 0;
  for (int x = 0; x < width; ++x) {
    const std::size_t t = before * static_cast<std::size_t>(T) / std::max<std::size_t>(1, size_);
    column_thread[static_cast<std::size_t>(x)] = static_cast<int>(std::min<std::size_t>(T - 1, t));
    before += per_column[static_cast<std::size_t>(x)];
  }
  // The columns within reach_x of another thread's (the only ones whose pixels can conflict across
  // threads; the threads' columns are contiguous), each a slot in a map of the pass index last
  // drawn there.
  auto thread_at = [&](int x) { return column_thread[static_cast<std::size_t>(std::clamp(x, 0, width - 1))]; };
  std::vector<int> slot(static_cast<std::size_t>(width), -1);
  int slots = 0;
  for (int x = 0; x < width; ++x) {
    if (thread_at(x - reach_x) != thread_at(x + reach_x)) slot[static_cast<std::size_t>(x)] = slots++;
  }
  std::vector<std::ptrdiff_t> last(static_cast<std::size_t>(slots) * height, -1);
  std::vector<std::ptrdiff_t> need(static_cast<std::size_t>(T));
  for (std::size_t i = 0; i < size_; ++i) {
    const cv::Point p = order[i];
    const int t = thread_at(p.x);
    std::vector<std::size_t>& mine = pixels_[static_cast<std::size_t>(t)];
    mine.push_back(i);
    const int s = slot[static_cast<std::size_t>(p.x)];
    if (s < 0) continue;
    // The map holds only earlier pixels: the latest of each other thread that conflicts with p.
    std::fill(need.begin(), need.end(), -1);
    for (int y = std::max(0, p.y - reach_y); y <= std::min(height - 1, p.y + reach_y); ++y) {
      for (int x = std::max(0, p.x - reach_x); x <= std::min(width - 1, p.x + reach_x); ++x) {
        const int sx = slot[static_cast<std::size_t>(x)];
        if (sx < 0) continue;
        const std::ptrdiff_t j = last[static_cast<std::size_t>(y) * slots + sx];
        const int u = thread_at(x);
        if (j >= 0 && u != t) need[static_cast<std::size_t>(u)] = std::max(need[static_cast<std::size_t>(u)], j);
      }
    }
    for (int u = 0; u < T; ++u) {
      const std::ptrdiff_t j = need[static_cast<std::size_t>(u)];
      if (j >= 0) waits_[static_cast<std::size_t>(t)].push_back({mine.size() - 1, u, static_cast<std::size_t>(j)});
    }
    last[static_cast<std::size_t>(p.y) * slots + s] = static_cast<std::ptrdiff_t>(i);
  }
  for (const std::vector<Wait>& waits : waits_) {
    for (const Wait& w : waits) {
      const std::vector<std::size_t>& theirs = pixels_[static_cast<std::size_t>(w.thread)];
      const auto k = std::lower_bound(theirs.begin(), theirs.end(), w.index) - theirs.begin();
      announced_[static_cast<std::size_t>(w.thread)].push_back(static_cast<std::size_t>(k));
    }
  }
  for (std::vector<std::size_t>& a : announced_) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
}

void BandSchedule::run(const std::function<void(int thread, std::size_t i)>& draw) const {
  const int T = threads();
  if (T == 1) {
    for (std::size_t i = 0; i < size_; ++i) {
      if (i % 4096 == 0) throw_if_cancelled();
      draw(0, i);
    }
    return;
  }
  if (lockstep_asked()) return lockstep(draw);
  // Each thread's progress: a pass index before which it has drawn all its pixels, published after
  // each pixel another thread waits for (the pass's size once it has drawn them all, or stopped).
  std::vector<Progress> progress(static_cast<std::size_t>(T));
  // Set when cancellation is asked or a draw throws: every thread then stops before its next pixel,
  // and a thread that stops releases the threads waiting on it.
  std::atomic<bool> stop{false};
  on_threads(T, [&](int t) {
    const std::vector<std::size_t>& mine = pixels_[static_cast<std::size_t>(t)];
    const std::vector<Wait>& waits = waits_[static_cast<std::size_t>(t)];
    const std::vector<std::size_t>& announced = announced_[static_cast<std::size_t>(t)];
    Progress& drawn = progress[static_cast<std::size_t>(t)];
    try {
      std::size_t w = 0, a = 0;
      for (std::size_t k = 0; k < mine.size(); ++k) {
        if (k % 1024 == 0 && cancelled()) stop.store(true);
        for (; w < waits.size() && waits[w].before == k; ++w) {
          const std::size_t past = waits[w].index + 1;
          progress[static_cast<std::size_t>(waits[w].thread)].wait_for(past, past);
        }
        if (stop.load(std::memory_order_relaxed)) break;
        draw(t, mine[k]);
        if (a < announced.size() && announced[a] == k) {
          ++a;
          drawn.publish(mine[k] + 1);
        }
      }
    } catch (...) {
      stop.store(true);
      drawn.publish(size_);
      throw;  // on_threads carries it to the caller once every thread has stopped
    }
    drawn.publish(size_);  // stopped or done: release the waiters (a stopped run's work is discarded)
  });
  if (stop.load()) throw Cancelled();
}

void BandSchedule::lockstep(const std::function<void(int thread, std::size_t i)>& draw) const {
  const auto T = static_cast<std::size_t>(threads());
  std::vector<std::size_t> at(T, 0), wait_at(T, 0);  // each thread's next pixel and next wait
  auto drawn = [&](std::size_t u, std::size_t index) {  // thread u has drawn its pixels up to index
    const auto& theirs = pixels_[u];
    return at[u] == theirs.size() || theirs[at[u]] > index;
  };
  for (std::size_t done = 0; done < size_; ++done) {
    if (done % 4096 == 0) throw_if_cancelled();
    std::size_t pick = T;
    for (std::size_t t = 0; t < T; ++t) {
      if (at[t] == pixels_[t].size()) continue;
      bool ready = true;
      for (std::size_t w = wait_at[t]; ready && w < waits_[t].size() && waits_[t][w].before == at[t]; ++w) {
        ready = drawn(static_cast<std::size_t>(waits_[t][w].thread), waits_[t][w].index);
      }
      if (ready && (pick == T || pixels_[t][at[t]] > pixels_[pick][at[pick]])) pick = t;
    }
    // Some thread is always ready: the earliest pixel not drawn waits for none.
    const std::vector<Wait>& waits = waits_[pick];
    while (wait_at[pick] < waits.size() && waits[wait_at[pick]].before == at[pick]) ++wait_at[pick];
    draw(static_cast<int>(pick), pixels_[pick][at[pick]++]);
  }
}

}  // namespace ss::synth::detail
