#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "ss/analogy/progress.hpp"

namespace ss::analogy {

namespace {

std::string seconds(double s) {
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%d min %02d s", int(s) / 60, int(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%d h %02d min", int(s) / 3600, int(s) % 3600 / 60);
  }
  return buf;
}

}  // namespace

std::string TerminalProgressBar::format(const Progress& p, int width) {
  const double f = std::clamp(p.fraction, 0.0, 1.0);
  const int filled = static_cast<int>(std::floor(f * width));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  char head[96];
  // Levels count down from the coarsest; show them as "level 1/4" in the order they run.
  std::snprintf(head, sizeof head, "analogy level %d/%d row %4d/%d [", p.levels - p.level, p.levels, p.row, p.rows);
  char tail[32];
  std::snprintf(tail, sizeof tail, "] %3d%%  ", static_cast<int>(std::floor(f * 100)));
  std::string s = head + bar + tail + seconds(p.elapsed_s) + " elapsed";
  if (p.remaining_s >= 0) s += ", ~" + seconds(p.remaining_s) + " left";
  return s;
}

TerminalProgressBar::TerminalProgressBar(bool quiet, std::FILE* out, double min_interval_s)
    : out_(out), active_(!quiet && out && isatty(fileno(out))), min_interval_s_(min_interval_s) {}

TerminalProgressBar::~TerminalProgressBar() {
  if (drawn_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

void TerminalProgressBar::update(const Progress& p) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool level_end = p.row == p.rows;
  if (drawn_ && !level_end && std::chrono::duration<double>(now - last_).count() < min_interval_s_) return;
  last_ = now;
  // \r and clear to the end of the line, so a shorter line leaves nothing behind.
  std::fprintf(out_, "\r%s\033[K", format(p).c_str());
  std::fflush(out_);
  drawn_ = true;
}

}  // namespace ss::analogy
