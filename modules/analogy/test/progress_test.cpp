#include "ss/analogy/progress.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "fixtures.hpp"
#include "ss/analogy/analogy.hpp"
#include "ss/core/cancel.hpp"

namespace ss::analogy {
namespace {

TEST(Progress, ReportsEveryRowOfEveryLevelWithGrowingFraction) {
  const StyleAtlas atlas = testing::drawn_sphere(12, 4, 1);
  const GBuffer gb = testing::ellipsoid(30, 26, 11, 10, 9, 3);
  synth::Options so;
  so.search = synth::Search::FullFlann;
  Options ao;
  ao.levels = 2;
  // The callback paces the run: it waits until kPace x fraction seconds have passed, so that the
  // run proceeds at a known, steady rate (the synthesis itself takes about a millisecond).
  constexpr double kPace = 2.0;
  using Clock = std::chrono::steady_clock;
  struct Seen {
    Progress p;
    double wall_s;  // the test's own clock at the report, from just before the call
  };
  std::vector<Seen> seen;
  const auto t0 = Clock::now();
  synthesize(atlas, gb, so, ao, [&](const Progress& p) {
    seen.push_back({p, std::chrono::duration<double>(Clock::now() - t0).count()});
    std::this_thread::sleep_until(Clock::now() + std::chrono::duration<double>(kPace * p.fraction - p.elapsed_s));
  });
  // Level 1 (15 x 13 rows) then level 0 (30 x 26), each with a start report.
  ASSERT_EQ(seen.size(), std::size_t(13 + 1 + 26 + 1));
  EXPECT_EQ(seen.front().p.level, 1);
  EXPECT_EQ(seen.back().p.level, 0);
  EXPECT_EQ(seen.back().p.row, 26);
  EXPECT_NEAR(seen.back().p.fraction, 1.0, 1e-9);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const Progress& p = seen[i].p;
    SCOPED_TRACE(i);
    if (i > 0) {
      EXPECT_GE(p.fraction, seen[i - 1].p.fraction);
      EXPECT_GE(p.elapsed_s, seen[i - 1].p.elapsed_s);
      // The paced waits before this report are inside the run's elapsed time, which is inside the
      // test's own measure of it.
      EXPECT_GE(p.elapsed_s, kPace * seen[i - 1].p.fraction - 1e-3);
    }
    EXPECT_LE(p.elapsed_s, seen[i].wall_s);
    // The estimate is elapsed x (1 - f) / f (progress.hpp), unknown (-1) before any work is done.
    EXPECT_EQ(p.remaining_s, p.fraction > 0 ? p.elapsed_s * (1 - p.fraction) / p.fraction : -1.0);
  }
  EXPECT_NEAR(seen.back().p.remaining_s, 0.0, 1e-6);
  // At a steady rate the estimate only falls: over the second half each report's wait is about
  // kPace x 3% (a level-0 row) = 60 ms, against which 20 ms covers a late wake-up on a loaded machine.
  for (std::size_t i = 1; i < seen.size(); ++i) {
    if (seen[i - 1].p.fraction < 0.5) continue;
    EXPECT_LE(seen[i].p.remaining_s, seen[i - 1].p.remaining_s + 0.02) << i;
  }
}

TEST(Progress, ACallbackCanStopTheRun) {
  const StyleAtlas atlas = testing::drawn_sphere(12, 4, 1);
  const GBuffer gb = testing::ellipsoid(30, 26, 11, 10, 9, 3);
  synth::Options so;
  so.search = synth::Search::FullExact;
  Options ao;
  ao.levels = 1;
  int calls = 0;
  EXPECT_THROW(synthesize(atlas, gb, so, ao,
                          [&](const Progress&) {
                            if (++calls == 3) throw Cancelled();
                          }),
               Cancelled);
  EXPECT_EQ(calls, 3);
}

TEST(Progress, BarTextHasLevelRowPercentAndTimes) {
  Progress p;
  p.level = 0;
  p.levels = 4;
  p.row = 120;
  p.rows = 800;
  p.fraction = 0.5;
  p.elapsed_s = 75;
  p.remaining_s = 75;
  const std::string s = TerminalProgressBar::format(p, 10);
  EXPECT_NE(s.find("level 4/4"), std::string::npos) << s;
  EXPECT_NE(s.find(" 120/800"), std::string::npos) << s;
  EXPECT_NE(s.find("[#####.....]"), std::string::npos) << s;
  EXPECT_NE(s.find(" 50%"), std::string::npos) << s;
  EXPECT_NE(s.find("1 min 15 s elapsed, ~1 min 15 s left"), std::string::npos) << s;
  p.remaining_s = -1;
  EXPECT_EQ(TerminalProgressBar::format(p, 10).find("left"), std::string::npos);
}

TEST(Progress, QuietWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    TerminalProgressBar bar(false, f);
    EXPECT_FALSE(bar.active());
    Progress p;
    p.rows = 1;
    p.row = 1;
    bar.update(p);
  }
  EXPECT_EQ(std::ftell(f), 0L);
  std::fclose(f);
  TerminalProgressBar quiet(true);
  EXPECT_FALSE(quiet.active());
}

}  // namespace
}  // namespace ss::analogy
