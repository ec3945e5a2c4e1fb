// Progress bars on a terminal: one line redrawn in place, silent when the stream is not a terminal
// (a pipe, a file, CI logs) or when asked to be quiet. The text is made by plain functions, so that
// tests and other front ends can read it. Libraries report progress through callbacks; drawing is
// an app's choice.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace ss {

// "12.3 s", "1 min 15 s", "2 h 05 min".
std::string duration_text(double seconds);

// "<head> [#####.....]  50%  1 min 15 s elapsed, ~1 min 15 s left": `width` marks, the share
// `fraction` (clamped to 0..1) filled; no "left" while `remaining_s` < 0 (not known yet).
std::string progress_text(std::string_view head, double fraction, double elapsed_s, double remaining_s, int width = 24);

// One line on a terminal, redrawn in place ("\r", the text, clear to the end of the line) at most
// every `min_interval_s`, unless a draw is forced. Destroyed after drawing, it ends the line.
class TerminalLine {
 public:
  explicit TerminalLine(bool quiet = false, std::FILE* out = stderr, double min_interval_s = 0.1);
  ~TerminalLine();
  TerminalLine(const TerminalLine&) = delete;
  TerminalLine& operator=(const TerminalLine&) = delete;

  // Draws `text` unless inactive, or drawn less than min_interval_s ago and not `force`d.
  void draw(const std::string& text, bool force = false);
  // Whether anything will be drawn: not quiet and `out` a terminal.
  bool active() const { return active_; }

 private:
  std::FILE* out_;
  bool active_;
  bool drawn_ = false;
  double min_interval_s_;
  std::chrono::steady_clock::time_point last_{};
};

// The frames of a sequence:
//   frames  12/240 [#.......................]   5%  3.1 s elapsed, ~59 s left
// The clock starts at construction; the estimate is elapsed x (frames - done) / done, unknown
// before the first frame. The last frame's line is always drawn.
class FrameProgressBar {
 public:
  explicit FrameProgressBar(int frames, bool quiet = false, std::FILE* out = stderr, double min_interval_s = 0.1);

  // `done` frames of the sequence are finished (written).
  void update(int done);
  bool active() const { return line_.active(); }

  static std::string format(int done, int frames, double elapsed_s, double remaining_s, int width = 24);
  // elapsed x (frames - done) / done; -1 while done is 0.
  static double remaining(int done, int frames, double elapsed_s);

 private:
  TerminalLine line_;
  int frames_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ss
