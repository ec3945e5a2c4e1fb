// The silhouette pass reads the band around the drawn sphere only at clean angles (the outline or
// the paper, ss/core/surroundings.hpp). An angle in a run of sectors that are not clean is taken to
// the clean run beside its nearer end, mirrored at that end and folded back and forth within the
// clean run when it is the longer: continuous where the runs meet, and the copies along a long
// shadow come from a stretch of clean rim rather than from one place. A margin of half a sector
// (at most a quarter of the clean run) keeps the copies off the border, where a sector's class is
// least certain. Internal to ss_synth.
#pragma once

#include <vector>

#include "ss/core/surroundings.hpp"

namespace ss::synth::detail {

class CleanAngles {
 public:
  explicit CleanAngles(const Surroundings& s);

  // No sector is clean (the band then holds nothing to copy: the pass leaves it to the paper).
  bool none() const { return none_; }
  // The angle to read for `angle_deg` (degrees as in surroundings.hpp, any finite value): itself
  // where its sector is clean, in [0, 360) otherwise.
  double map(double angle_deg) const;

 private:
  struct Run {
    double from = 0, length = 0;  // degrees, counter-clockwise from `from`
    bool clean = false;
  };
  std::vector<Run> runs_;         // the circle cut into maximal runs, in angle order
  std::vector<int> run_of_;       // per sector, its run
  double sector_deg_ = 360;
  bool none_ = false;
};

}  // namespace ss::synth::detail
