// The tone box (tone_box.hpp) against direct sums over the box: a scan-line sweep over random
// masks (rows with gaps, objects cut by the image's border) that draws a random part of the object,
// at several radii, with and without the tone errors.
#include "../src/tone_box.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "ss/core/image.hpp"
#include "ss/core/rng.hpp"

namespace ss::synth {
namespace {

using detail::ToneBox;

struct Direct {
  int count = 0;
  double luminance = 0;
  std::int64_t errors = 0;
};

// Sweeps `mask` in scan-line order, drawing each object pixel with probability 0.85 (random
// luminance of an 8-bit colour, random tone error), and compares the box before each object
// pixel with the sums over the drawn pixels it covers. Returns the object pixels checked.
int sweep_and_compare(const cv::Mat& mask, int radius, bool errors, Rng& rng, const std::string& what) {
  const int W = mask.cols, H = mask.rows;
  const std::vector<detail::RowSpan> rows = detail::object_rows(mask);
  std::vector<std::uint8_t> drawn(static_cast<std::size_t>(W) * H, 0);
  // Undrawn pixels hold NaN: a sum that read one would show it.
  std::vector<float> luminance(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::quiet_NaN());
  std::vector<std::int32_t> error(static_cast<std::size_t>(W) * H, 0);
  auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * W + x; };
  auto row = [&](int r) {
    if (r < 0) return ToneBox::Row{};
    return ToneBox::Row{drawn.data() + at(0, r), luminance.data() + at(0, r), error.data() + at(0, r)};
  };
  auto direct = [&](int x, int y) {
    Direct d;
    for (int v = std::max(0, y - radius); v <= y; ++v) {
      for (int u = std::max(0, x - radius); u <= std::min(W - 1, x + radius); ++u) {
        if (v == y && u >= x) break;
        if (!drawn[at(u, v)]) continue;
        d.count += 1;
        d.luminance += luminance[at(u, v)];
        d.errors += error[at(u, v)];
      }
    }
    return d;
  };
  ToneBox box(W, radius, errors);
  std::vector<ToneBox::Row> above(static_cast<std::size_t>(radius));
  int checked = 0, wrong = 0;
  for (int y = 0; y < H; ++y) {
    const detail::RowSpan span = rows[static_cast<std::size_t>(y)];
    if (span.empty()) continue;
    for (int i = 0; i < radius; ++i) above[static_cast<std::size_t>(i)] = row(y - radius + i);
    box.begin_row(span, above.data(), errors ? error.data() + at(0, y) : nullptr);
    for (int x = span.first; x <= span.last; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      box.read_above(x + static_cast<int>(rng.below(3)));  // in batches of 1 to 3 columns, or none
      box.move_to(x);
      const Direct d = direct(x, y);
      wrong += box.count(x) != d.count || box.luminance_sum(x) != d.luminance ||
               box.error_sum(x) != (errors ? d.errors : 0);
      ++checked;
      if (rng.uniform() < 0.85) {  // drawn
        const cv::Vec3b c(static_cast<uchar>(rng.below(256)), static_cast<uchar>(rng.below(256)),
                          static_cast<uchar>(rng.below(256)));
        drawn[at(x, y)] = 1;
        luminance[at(x, y)] = ss::luminance(c);
        error[at(x, y)] = static_cast<std::int32_t>(rng.below(200001)) - 100000;
        box.draw(x, luminance[at(x, y)], error[at(x, y)]);
      }
    }
  }
  EXPECT_EQ(wrong, 0) << what << ", radius " << radius << (errors ? ", with errors" : "");
  return checked;
}

TEST(ToneBox, MatchesDirectSumsOnRandomMasks) {
  // The luminances are floats of an 8-bit colour: their double sums are exact, in any order.
  Rng rng(41);
  int checked = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const int W = 10 + static_cast<int>(rng.below(50)), H = 10 + static_cast<int>(rng.below(50));
    const cv::Mat mask = testing::random_mask(rng, W, H);
    for (int radius : {1, 2, 3, 7}) {
      for (bool errors : {false, true}) {
        checked += sweep_and_compare(mask, radius, errors, rng, "trial " + std::to_string(trial));
      }
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(ToneBox, FullRowsAndARadiusWiderThanTheImage) {
  Rng rng(42);
  const cv::Mat full(12, 9, CV_8UC1, cv::Scalar(255));
  for (int radius : {1, 4, 20}) sweep_and_compare(full, radius, true, rng, "full mask");
  cv::Mat column(30, 5, CV_8UC1, cv::Scalar(0));
  column.col(2).setTo(255);  // one object column: the box's columns beyond it are empty
  for (int radius : {1, 3}) sweep_and_compare(column, radius, true, rng, "one column");
}

}  // namespace
}  // namespace ss::synth
