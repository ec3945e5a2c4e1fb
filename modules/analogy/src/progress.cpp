#include "ss/analogy/progress.hpp"

#include <cstdio>
#include <string>

namespace ss::analogy {

std::string TerminalProgressBar::format(const Progress& p, int width) {
  char head[96];
  // Levels count down from the coarsest; show them as "level 1/4" in the order they run.
  std::snprintf(head, sizeof head, "analogy level %d/%d row %4d/%d", p.levels - p.level, p.levels, p.row, p.rows);
  return progress_text(head, p.fraction, p.elapsed_s, p.remaining_s, width);
}

TerminalProgressBar::TerminalProgressBar(bool quiet, std::FILE* out, double min_interval_s)
    : line_(quiet, out, min_interval_s) {}

void TerminalProgressBar::update(const Progress& p) {
  if (!line_.active()) return;
  line_.draw(format(p), p.row == p.rows);  // the end of a level is always drawn
}

}  // namespace ss::analogy
