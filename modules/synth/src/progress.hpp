// One thread's progress through its work, as other threads wait on it (internal to ss_synth: the
// wavefront's rows and the silhouette pass's band schedule).
#pragma once

#include <atomic>
#include <cstddef>
#include <limits>

namespace ss::synth::detail {

// A count of work done that only grows, published by the one thread that does the work and waited
// on by any others. A waiter spins briefly (waits between threads that both run are short), then
// sleeps until woken (so that on a busy machine, when the thread it waits on has lost its core, it
// gives its own core away instead of holding it). A line of its own, so that threads publishing
// neighbouring counters do not fight over it.
class alignas(64) Progress {
 public:
  // Sets the count to `done` (at least the count before); wakes the sleepers whose wake-up count
  // it reaches.
  void publish(std::size_t done) {
    done_.store(done, std::memory_order_seq_cst);
    if (done >= wake_at_.load(std::memory_order_seq_cst)) wake_sleepers();
  }
  // Returns the count once it is at least `need`, having slept, if it sleeps, until it reaches
  // `later` >= need (so that a thread that fell asleep wakes with a batch of work instead of once
  // per published step).
  std::size_t wait_for(std::size_t need, std::size_t later) {
    const std::size_t v = done_.load(std::memory_order_acquire);
    return v >= need ? v : wait_slowly(need, later);
  }

 private:
  static constexpr std::size_t kNobody = std::numeric_limits<std::size_t>::max();
  std::size_t wait_slowly(std::size_t need, std::size_t later);
  void wake_sleepers();

  std::atomic<std::size_t> done_{0};
  // The least wake-up count of the sleepers (kNobody: none asleep). A wake-up clears it and wakes
  // every sleeper; those not yet at their count ask again.
  std::atomic<std::size_t> wake_at_{kNobody};
  // Bumped by every wake-up; the sleepers sleep on it (a futex word: 32 bits).
  std::atomic<int> wakes_{0};
};

}  // namespace ss::synth::detail
