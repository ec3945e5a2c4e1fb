#include "tone_box.hpp"

namespace ss::synth::detail {

ToneBox::ToneBox(int width, int radius, bool errors)
    : width_(width), radius_(radius), column_sum_(width, 0.0), column_count_(width, 0), column_error_(width, 0),
      prefix_sum_(width + 1, 0.0), prefix_count_(width + 1, 0), prefix_error_(width + 1, 0),
      row_sum_(width + 1, 0.0), row_count_(width + 1, 0), row_error_(width + 1, 0),
      ring_(errors ? static_cast<std::size_t>(radius + 2) * width : 0, 0), drawn_first_(width), drawn_last_(-1) {}

void ToneBox::add(const Row& row, int r, int sign) {
  if (!row.drawn || r < 0) return;
  const std::int32_t* errors = ring_.empty() ? nullptr : ring_row(r);
  for (int x = row.columns.first; x <= row.columns.last; ++x) {
    if (row.drawn[x]) {
      column_sum_[x] += static_cast<double>(sign) * row.luminance[x];
      column_count_[x] += sign;
      if (errors) column_error_[x] += sign * static_cast<std::int64_t>(errors[x]);
    }
  }
}

void ToneBox::begin_row(int y, RowSpan columns, const Row& entering, const Row& leaving) {
  add(entering, y - 1, 1);
  add(leaving, y - 1 - radius_, -1);
  if (entering.drawn && !entering.columns.empty()) {
    drawn_first_ = std::min(drawn_first_, entering.columns.first);
    drawn_last_ = std::max(drawn_last_, entering.columns.last);
  }
  // The prefixes are written only where row y reads them (columns first - R .. last + R), with the
  // values prefixes over whole rows take there: exactly +0 left of every column drawn so far,
  // constant right of them (the column sums are 0 outside drawn_first_ .. drawn_last_).
  const int lo = std::max(0, columns.first - radius_), hi = std::min(width_, columns.last + radius_ + 1);
  if (!columns.empty()) {
    for (int i = lo; i <= std::min(hi, drawn_first_); ++i) prefix_sum_[i] = 0.0, prefix_count_[i] = 0, prefix_error_[i] = 0;
    if (drawn_first_ <= drawn_last_ && hi > drawn_first_) {
      const int end = std::min(hi, drawn_last_ + 1);
      double sum = 0.0;
      int count = 0;
      std::int64_t error = 0;
      for (int x = drawn_first_; x < end; ++x) {
        sum = sum + column_sum_[x];
        count += column_count_[x];
        error += column_error_[x];
        prefix_sum_[x + 1] = sum;
        prefix_count_[x + 1] = count;
        prefix_error_[x + 1] = error;
      }
      for (int i = end + 1; i <= hi; ++i) prefix_sum_[i] = sum, prefix_count_[i] = count, prefix_error_[i] = error;
    }
  }
  for (int i = lo; i <= columns.first; ++i) row_sum_[i] = 0.0, row_count_[i] = 0, row_error_[i] = 0;
  current_errors_ = ring_.empty() ? nullptr : ring_row(y);
}

}  // namespace ss::synth::detail
