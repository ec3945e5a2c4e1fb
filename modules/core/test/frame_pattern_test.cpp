#include "ss/core/frame_pattern.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace ss {
namespace {

TEST(FramePattern, NumbersFramesAsPrintfWould) {
  for (const char* text : {"walk_%04d.obj", "turn_%d.png", "%3d-x", "a%%b_%02d%%.ply", "%0d"}) {
    const FramePattern p(text, "--out");
    for (const long long n : {0LL, 7LL, 42LL, 12345LL}) {
      char want[64];
      std::snprintf(want, sizeof want, text, int(n));  // the literal patterns above, not user text
      EXPECT_EQ(p.path(n), want) << text << " " << n;
    }
  }
  EXPECT_TRUE(FramePattern::is_pattern("a_%04d.png"));
  EXPECT_FALSE(FramePattern::is_pattern("a.png"));
  EXPECT_FALSE(FramePattern::is_pattern("100%%.png"));
  EXPECT_THROW(FramePattern("a_%d.png", "--out").path(-1), std::invalid_argument);
}

TEST(FramePattern, RefusesAnythingButOneIntegerConversion) {
  for (const char* text : {"walk.obj", "%d_%d.obj", "%s.obj", "%x.obj", "%-4d.obj", "%10d.obj", "%4.obj", "a%", "%ld.obj",
                           "%%d.obj"}) {
    try {
      FramePattern p(text, "--mesh-sequence");
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), std::string("--mesh-sequence = '") + text +
                                           "': expected a file name with one frame number conversion such as %04d or "
                                           "%d (%% for a literal %)");
    }
  }
}

}  // namespace
}  // namespace ss
