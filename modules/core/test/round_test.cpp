// round_half_away against std::lround, the definition it replaces in per-pixel loops.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ss/core/rng.hpp"
#include "ss/core/round.hpp"

namespace ss {
namespace {

TEST(Round, HalfAwayFromZeroIsLround) {
  std::vector<double> xs = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 254.5, 255.0, 1e15 + 0.5, -1e15 - 0.5,
                            0.49999999999999994, -0.49999999999999994, 4503599627370495.5, -4503599627370495.5, 1e16 + 2, -1e300, 1e300};
  for (double x : {0.5, 1.5, 127.5, 254.5, 1000.5}) {
    xs.push_back(std::nextafter(x, 0.0));
    xs.push_back(std::nextafter(x, 1e300));
    xs.push_back(-std::nextafter(x, 0.0));
    xs.push_back(-std::nextafter(x, 1e300));
  }
  Rng rng(3);
  for (int i = 0; i < 100000; ++i) xs.push_back(rng.uniform(-1000.0, 1000.0));
  for (double x : xs) ASSERT_EQ(round_half_away(x), std::lround(x)) << "x = " << x;
}

}  // namespace
}  // namespace ss
