// The coherent search's silhouette pass on several threads with exactly the sequential result
// (internal to ss_synth).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace ss::synth::detail {

// The pass draws the band's pixels one after the other in a fixed order, each reading the output
// (as drawn so far) within reach_x columns and reach_y rows of it and writing its own pixel. Two
// pixels nearer than that in both directions conflict and must keep their order; the others may be
// drawn in any order and the bytes are the same. Each of `threads` threads takes the pixels of a
// band of columns (as many pixels each as the columns allow), in the pass's order, and before a
// pixel that conflicts with an earlier pixel of another thread it waits until that thread has drawn
// it. Only pixels within reach_x columns of a split can conflict across threads: on an object's
// band, where the outline crosses a split, a few dozen pixels of each ring of equal distance.
class BandSchedule {
 public:
  BandSchedule(const std::vector<cv::Point>& order, int reach_x, int reach_y, int threads);

  int threads() const { return static_cast<int>(pixels_.size()); }

  // draw(t, i) draws pixel order[i] on thread t (0 .. threads-1; 0 is the caller's); a waiting
  // thread waits on the other's Progress (progress.hpp). When cancellation is requested, or a draw
  // throws, every thread stops before its next pixel (a thread that stops releases the threads
  // waiting on it) and, once all have stopped, the draw's exception (the lowest thread's, when
  // several throw) or ss::Cancelled is thrown here.
  //
  // SS_SYNTH_WAVEFRONT=lockstep (as for the wavefront, wavefront.hpp) draws on the calling thread
  // in the most disordered order the waits allow: at every step, of the threads whose next pixel
  // may be drawn, the one whose pixel comes last in the pass. A missing wait then draws a pixel
  // before an earlier conflicting one wherever the split meets the band.
  void run(const std::function<void(int thread, std::size_t i)>& draw) const;

 private:
  // Before its pixel number `before` (in its own list) a thread waits until `thread` has drawn
  // every pixel of its own up to pass index `index`.
  struct Wait {
    std::size_t before;
    int thread;
    std::size_t index;
  };
  void lockstep(const std::function<void(int thread, std::size_t i)>& draw) const;

  std::size_t size_ = 0;                          // pixels in the pass
  std::vector<std::vector<std::size_t>> pixels_;  // each thread's pass indices, increasing
  std::vector<std::vector<Wait>> waits_;          // each thread's waits, by `before`
  std::vector<std::vector<std::size_t>> announced_;  // each thread's pixels others wait for (places in its list)
};

}  // namespace ss::synth::detail
