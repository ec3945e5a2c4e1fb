#include "clean_angles.hpp"

#include <algorithm>
#include <cmath>

namespace ss::synth::detail {

namespace {

double wrap(double a) {
  a = std::fmod(a, 360.0);
  return a < 0 ? a + 360.0 : a;
}

// t folded back and forth into [0, span]: 0, 1, ..., span, span - 1, ..., 0, 1, ...
double fold(double t, double span) {
  if (span <= 0) return 0;
  const double p = std::fmod(t, 2 * span);
  return p <= span ? p : 2 * span - p;
}

}  // namespace

CleanAngles::CleanAngles(const Surroundings& s) {
  if (!s.known() || s.clean_count() == s.size()) return;  // every angle is read as it is
  none_ = s.clean_count() == 0;
  if (none_) return;
  const int n = s.size();
  sector_deg_ = s.sector_deg();
  // Start at a sector whose class differs from the one before it: every run is then whole.
  int first = 0;
  while (s.clean(first) == s.clean((first + n - 1) % n)) ++first;
  run_of_.assign(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < n; ++k) {
    const int i = (first + k) % n;
    if (k == 0 || s.clean(i) != s.clean((i + n - 1) % n)) runs_.push_back({i * sector_deg_, 0, s.clean(i)});
    runs_.back().length += sector_deg_;
    run_of_[static_cast<std::size_t>(i)] = static_cast<int>(runs_.size()) - 1;
  }
}

double CleanAngles::map(double angle_deg) const {
  if (runs_.empty()) return angle_deg;
  const double a = wrap(angle_deg);
  const int sector = std::min(static_cast<int>(a / sector_deg_), static_cast<int>(run_of_.size()) - 1);
  const int r = run_of_[static_cast<std::size_t>(sector)];
  const Run& run = runs_[static_cast<std::size_t>(r)];
  if (run.clean) return angle_deg;
  // Runs alternate, so both neighbours are clean (one run when there are only two).
  const int count = static_cast<int>(runs_.size());
  const Run& before = runs_[static_cast<std::size_t>((r + count - 1) % count)];
  const Run& after = runs_[static_cast<std::size_t>((r + 1) % count)];
  const double into = wrap(a - run.from);  // degrees past the run's start, [0, length)
  if (into < 0.5 * run.length) {
    const double margin = std::min(0.5 * sector_deg_, 0.25 * before.length);
    return wrap(run.from - margin - fold(into, before.length - 2 * margin));
  }
  const double margin = std::min(0.5 * sector_deg_, 0.25 * after.length);
  return wrap(run.from + run.length + margin + fold(run.length - into, after.length - 2 * margin));
}

}  // namespace ss::synth::detail
