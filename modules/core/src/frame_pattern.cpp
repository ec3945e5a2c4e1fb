#include "ss/core/frame_pattern.hpp"

#include "ss/core/check.hpp"

namespace ss {

namespace {

constexpr std::string_view kExpected = "a file name with one frame number conversion such as %04d or %d (%% for a literal %)";

}  // namespace

bool FramePattern::is_pattern(std::string_view text) {
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] != '%') continue;
    if (text[i + 1] == '%') {
      ++i;
      continue;
    }
    return true;
  }
  return false;
}

FramePattern::FramePattern(std::string_view text, std::string_view what) : text_(text) {
  int conversions = 0;
  std::string* part = &before_;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      part->push_back(text[i]);
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '%') {
      part->push_back('%');
      ++i;
      continue;
    }
    // %[0][width]d
    std::size_t j = i + 1;
    bool zero = false;
    if (j < text.size() && text[j] == '0') {
      zero = true;
      ++j;
    }
    int width = 0, digits = 0;
    while (j < text.size() && text[j] >= '0' && text[j] <= '9') {
      width = width * 10 + (text[j] - '0');
      ++j;
      ++digits;
    }
    if (j >= text.size() || text[j] != 'd' || digits > 1 || ++conversions > 1) fail_arg(what, to_display(text), kExpected);
    zero_pad_ = zero;
    width_ = width;
    part = &after_;
    i = j;
  }
  if (conversions != 1) fail_arg(what, to_display(text), kExpected);
}

std::string FramePattern::path(long long number) const {
  check_arg(number >= 0, "frame number", number, "0 or more");
  std::string digits = std::to_string(number);
  if (static_cast<int>(digits.size()) < width_) digits.insert(0, static_cast<std::size_t>(width_) - digits.size(), zero_pad_ ? '0' : ' ');
  return before_ + digits + after_;
}

}  // namespace ss
