#include "ss/core/progress_bar.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace ss {
namespace {

TEST(ProgressBar, TextHasDoneTotalPercentAndTimes) {
  EXPECT_EQ(duration_text(3.14), "3.1 s");
  EXPECT_EQ(duration_text(75), "1 min 15 s");
  EXPECT_EQ(duration_text(7500), "2 h 05 min");
  EXPECT_EQ(FrameProgressBar::format(12, 240, 3.1, 58.9, 20), "frames   12/240 [#...................]   5%  3.1 s elapsed, ~58.9 s left");
  EXPECT_EQ(FrameProgressBar::format(0, 8, 0, -1, 8), "frames  0/8 [........]   0%  0.0 s elapsed");
  EXPECT_EQ(FrameProgressBar::format(8, 8, 2, 0, 8), "frames  8/8 [########] 100%  2.0 s elapsed, ~0.0 s left");
  EXPECT_EQ(FrameProgressBar::remaining(0, 8, 1.0), -1.0);
  EXPECT_DOUBLE_EQ(FrameProgressBar::remaining(2, 8, 1.0), 3.0);
  EXPECT_DOUBLE_EQ(FrameProgressBar::remaining(8, 8, 5.0), 0.0);
}

TEST(ProgressBar, QuietWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    FrameProgressBar bar(3, false, f);
    EXPECT_FALSE(bar.active());
    for (int i = 0; i <= 3; ++i) bar.update(i);
  }
  EXPECT_EQ(std::ftell(f), 0L);
  std::fclose(f);
}

// What the far side of a pseudo-terminal has been sent so far.
std::string drain(int master) {
  std::string s;
  char buf[4096];
  pollfd p{master, POLLIN, 0};
  while (::poll(&p, 1, 200) > 0) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;
    s.append(buf, static_cast<std::size_t>(n));
  }
  return s;
}

TEST(ProgressBar, DrawsInPlaceOnATerminalAndEndsTheLine) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  std::FILE* out = ::fdopen(slave, "w");
  ASSERT_NE(out, nullptr);
  {
    FrameProgressBar quiet(2, true, out);
    EXPECT_FALSE(quiet.active());
    quiet.update(2);
    FrameProgressBar bar(4, false, out, 3600.0);  // so long an interval that only forced draws show
    EXPECT_TRUE(bar.active());
    for (int i = 1; i <= 4; ++i) bar.update(i);
  }
  std::fflush(out);
  const std::string seen = drain(master);
  // The first draw, then the last frame's (forced), each from the line's start and clearing its
  // end, then the newline the bar writes when it goes (the terminal shows it as \r\n).
  EXPECT_EQ(seen.rfind("\rframes  1/4 [######", 0), 0u) << seen;
  EXPECT_NE(seen.find("\rframes  4/4 [########################] 100%"), std::string::npos) << seen;
  EXPECT_EQ(seen.find("frames  2/4"), std::string::npos) << seen;
  EXPECT_EQ(seen.find("2/2"), std::string::npos) << seen;  // the quiet bar drew nothing
  EXPECT_NE(seen.find("\033[K"), std::string::npos);
  EXPECT_EQ(seen.substr(seen.size() - 2), "\r\n");
  std::fclose(out);
  ::close(master);
}

}  // namespace
}  // namespace ss
