#include "ss/core/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace ss {

std::string duration_text(double s) {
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

std::string progress_text(std::string_view head, double fraction, double elapsed_s, double remaining_s, int width) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(std::floor(f * width));
  std::string s(head);
  s.append(" [").append(static_cast<std::size_t>(filled), '#').append(static_cast<std::size_t>(width - filled), '.');
  char percent[16];
  std::snprintf(percent, sizeof percent, "] %3d%%  ", static_cast<int>(std::floor(f * 100)));
  s += percent + duration_text(elapsed_s) + " elapsed";
  if (remaining_s >= 0) s += ", ~" + duration_text(remaining_s) + " left";
  return s;
}

TerminalLine::TerminalLine(bool quiet, std::FILE* out, double min_interval_s)
    : out_(out), active_(!quiet && out && isatty(fileno(out))), min_interval_s_(min_interval_s) {}

TerminalLine::~TerminalLine() {
  if (drawn_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

void TerminalLine::draw(const std::string& text, bool force) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && !force && std::chrono::duration<double>(now - last_).count() < min_interval_s_) return;
  last_ = now;
  // Clear to the end of the line, so that a shorter line leaves nothing behind.
  std::fprintf(out_, "\r%s\033[K", text.c_str());
  std::fflush(out_);
  drawn_ = true;
}

FrameProgressBar::FrameProgressBar(int frames, bool quiet, std::FILE* out, double min_interval_s)
    : line_(quiet, out, min_interval_s), frames_(frames), start_(std::chrono::steady_clock::now()) {}

double FrameProgressBar::remaining(int done, int frames, double elapsed_s) {
  return done > 0 ? elapsed_s * (frames - done) / done : -1.0;
}

std::string FrameProgressBar::format(int done, int frames, double elapsed_s, double remaining_s, int width) {
  char head[64];
  const int digits = static_cast<int>(std::to_string(std::max(frames, 0)).size());
  std::snprintf(head, sizeof head, "frames %*d/%d", digits + 1, done, frames);
  return progress_text(head, frames > 0 ? double(done) / frames : 1.0, elapsed_s, remaining_s, width);
}

void FrameProgressBar::update(int done) {
  if (!line_.active()) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  line_.draw(format(done, frames_, elapsed, remaining(done, frames_, elapsed)), done >= frames_);
}

}  // namespace ss
