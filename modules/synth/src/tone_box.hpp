// The tone box (internal to ss_synth): the sums over the feedback box that the coherent sweep's tone
// feedback and tone balance read, kept up to date as a scan-line sweep draws.
//
// The box of pixel (x, y) holds the drawn pixels in rows y - R .. y - 1, columns x - R .. x + R,
// and those of row y left of x (R = the radius). It gives their count, the double sum of their
// luminance and the sum of their tone errors (integers: 1/kErrorUnit levels, exact in any order).
// Per column it keeps the sums over the R rows above, a prefix of those over the columns row y
// reads, and row y's own prefix as the row is drawn; the tone errors of rows y - R - 1 .. y live in
// a ring. A row's luminance must not change between the row entering the box and leaving it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "object_rows.hpp"

namespace ss::synth::detail {

class ToneBox {
 public:
  static constexpr double kErrorUnit = 4096.0;

  // A drawn row as the box reads it: drawn[x] != 0 where drawn, the luminance at luminance[x], only
  // over its object columns. No row (above the image): drawn = nullptr.
  struct Row {
    const std::uint8_t* drawn = nullptr;
    const float* luminance = nullptr;
    RowSpan columns;
  };

  // `errors`: keep the tone errors too (the tone balance); without them error_sum() is 0.
  ToneBox(int width, int radius, bool errors);

  // Before row y, whose object columns are `columns`: row y - 1 enters the box, row y - 1 - R
  // leaves it.
  void begin_row(int y, RowSpan columns, const Row& entering, const Row& leaving);

  // Row y's tone errors (with `errors`): write pixel x's before step(x).
  std::int32_t* errors() { return current_errors_; }

  // After pixel x of row y, from its first object column to its last, drawn or not.
  void step(int x, bool drawn, float luminance) {
    row_sum_[x + 1] = drawn ? row_sum_[x] + static_cast<double>(luminance) : row_sum_[x];
    row_count_[x + 1] = row_count_[x] + (drawn ? 1 : 0);
    row_error_[x + 1] = row_error_[x] + (drawn && current_errors_ ? current_errors_[x] : 0);
  }

  // The box of pixel x of row y (after step(x - 1)).
  int count(int x) const {
    const int x0 = std::max(0, x - radius_), x1 = std::min(width_ - 1, x + radius_);
    return prefix_count_[x1 + 1] - prefix_count_[x0] + row_count_[x] - row_count_[x0];
  }
  double luminance_sum(int x) const {
    const int x0 = std::max(0, x - radius_), x1 = std::min(width_ - 1, x + radius_);
    return prefix_sum_[x1 + 1] - prefix_sum_[x0] + row_sum_[x] - row_sum_[x0];
  }
  std::int64_t error_sum(int x) const {
    const int x0 = std::max(0, x - radius_), x1 = std::min(width_ - 1, x + radius_);
    return prefix_error_[x1 + 1] - prefix_error_[x0] + row_error_[x] - row_error_[x0];
  }

 private:
  void add(const Row& row, int r, int sign);
  std::int32_t* ring_row(int r) { return ring_.data() + static_cast<std::size_t>(r % (radius_ + 2)) * width_; }

  int width_, radius_;
  // Per column, over the R rows above: luminance, count, tone errors.
  std::vector<double> column_sum_;
  std::vector<int> column_count_;
  std::vector<std::int64_t> column_error_;
  // Their prefix over the columns (entry x: columns < x), written where row y reads it.
  std::vector<double> prefix_sum_;
  std::vector<int> prefix_count_;
  std::vector<std::int64_t> prefix_error_;
  // Row y's prefix left of x.
  std::vector<double> row_sum_;
  std::vector<int> row_count_;
  std::vector<std::int64_t> row_error_;
  std::vector<std::int32_t> ring_;  // tone errors of rows y - R - 1 .. y (with `errors`)
  std::int32_t* current_errors_ = nullptr;
  int drawn_first_, drawn_last_;  // the columns that rows above y may have drawn
};

}  // namespace ss::synth::detail
