// How many syntheses run at once across all sessions: as many as the cores, so that eight tabs
// orbiting at once share the machine instead of thrashing it, and the full-image searches (seconds
// each) at most one fewer, so that a preview always finds a free worker.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <mutex>

#include "ss/core/row_bands.hpp"

namespace ss::studio {

class Gate {
 public:
  explicit Gate(int permits) : free_(std::max(1, permits)) {}
  void acquire() {
    std::unique_lock lock(mutex_);
    freed_.wait(lock, [&] { return free_ > 0; });
    --free_;
  }
  void release() {
    {
      std::lock_guard lock(mutex_);
      ++free_;
    }
    freed_.notify_one();
  }

 private:
  std::mutex mutex_;
  std::condition_variable freed_;
  int free_;
};

// Holds a permit for its lifetime.
class GatePass {
 public:
  explicit GatePass(Gate& g) : gate_(g) { gate_.acquire(); }
  ~GatePass() { gate_.release(); }
  GatePass(const GatePass&) = delete;
  GatePass& operator=(const GatePass&) = delete;

 private:
  Gate& gate_;
};

struct WorkerGates {
  explicit WorkerGates(int workers)
      : count(thread_count(workers)),
        any(count), full_search(std::max(1, count - 1)) {}
  int count;
  Gate any;          // every synthesis
  Gate full_search;  // full-flann and full-exact, taken before `any`
};

}  // namespace ss::studio
