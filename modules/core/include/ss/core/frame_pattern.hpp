// File names numbered by frame: a printf-style pattern with one integer conversion, as
// "walk_%04d.obj" or "turn_%d.png". Only %d with an optional 0 flag and width (up to 9) is a
// conversion, and %% is a literal %; anything else after a % is refused. The pattern is never
// handed to printf: a name from a user cannot become a format string.
#pragma once

#include <string>
#include <string_view>

namespace ss {

class FramePattern {
 public:
  // Throws std::invalid_argument "<what> = '<text>': expected ..." for a pattern without exactly
  // one conversion, or with another % sequence. `what` names the input ("--mesh-sequence").
  FramePattern(std::string_view text, std::string_view what);

  // The name of frame `number` (>= 0): "walk_%04d.obj", 7 -> "walk_0007.obj"; a number wider
  // than the width is written whole, as printf does.
  std::string path(long long number) const;
  const std::string& text() const { return text_; }

  // Whether `text` holds a % conversion at all (a plain file name does not).
  static bool is_pattern(std::string_view text);

 private:
  std::string text_, before_, after_;
  int width_ = 0;
  bool zero_pad_ = false;
};

}  // namespace ss
