// Progress reports of a long synthesis, and a terminal progress bar an app can pass as the
// callback. The library only calls the callback; printing is the app's choice.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include "ss/core/progress_bar.hpp"

namespace ss::analogy {

struct Progress {
  int level = 0;         // pyramid level being synthesised, 0 = finest
  int levels = 1;        // number of levels; they run from levels-1 (coarsest) down to 0
  int row = 0;           // rows of this level finished
  int rows = 0;          // rows of this level
  double fraction = 0;   // share of the whole run's estimated work done, 0..1
  double elapsed_s = 0;  // wall time since the run started
  double remaining_s = -1;  // estimate of what is left (elapsed * (1 - f) / f); -1 while unknown
};

// Called after each row of each level (and once when a level starts, row = 0). It may throw
// (e.g. ss::Cancelled) to stop the run.
using ProgressFn = std::function<void(const Progress&)>;

// A one-line bar on a terminal:
//   analogy level 2/4 row  120/400 [#########...........]  31%  12.3 s elapsed, ~27 s left
// Redrawn in place at most every `min_interval_s` (and at the end of each level), written to
// `out` (stderr by default). Quiet (draws nothing) when `quiet` is set or `out` is not a terminal.
// The drawing is core's (ss/core/progress_bar.hpp), which the frames of a sequence use too.
class TerminalProgressBar {
 public:
  explicit TerminalProgressBar(bool quiet = false, std::FILE* out = stderr, double min_interval_s = 0.1);
  TerminalProgressBar(const TerminalProgressBar&) = delete;
  TerminalProgressBar& operator=(const TerminalProgressBar&) = delete;

  void update(const Progress& p);
  // The callback to hand to synthesize(); the bar must outlive the run.
  ProgressFn callback() {
    return [this](const Progress& p) { update(p); };
  }
  bool active() const { return line_.active(); }

  // The text of one bar (no carriage return), for tests and other front ends.
  static std::string format(const Progress& p, int width = 24);

 private:
  TerminalLine line_;  // ends the line, if one was drawn, when the bar goes
};

}  // namespace ss::analogy
