#include "ss/analogy/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>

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
  std::vector<Progress> seen;
  synthesize(atlas, gb, so, ao, [&](const Progress& p) { seen.push_back(p); });
  // Level 1 (15 x 13 rows) then level 0 (30 x 26), each with a start report.
  ASSERT_EQ(seen.size(), std::size_t(13 + 1 + 26 + 1));
  EXPECT_EQ(seen.front().level, 1);
  EXPECT_EQ(seen.back().level, 0);
  EXPECT_EQ(seen.back().row, 26);
  EXPECT_NEAR(seen.back().fraction, 1.0, 1e-9);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i].fraction, seen[i - 1].fraction);
    EXPECT_GE(seen[i].elapsed_s, seen[i - 1].elapsed_s);
  }
  EXPECT_GE(seen.back().remaining_s, 0.0);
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
