#include "tone_box.hpp"

namespace ss::synth::detail {

ToneBox::ToneBox(int width, int radius, bool errors)
    : width_(width), radius_(radius), errors_on_(errors), above_drawn_(static_cast<std::size_t>(radius)),
      above_luminance_(static_cast<std::size_t>(radius)), above_errors_(static_cast<std::size_t>(radius)),
      nothing_drawn_(static_cast<std::size_t>(width), 0), zero_luminance_(static_cast<std::size_t>(width), 0.f),
      zero_errors_(static_cast<std::size_t>(width), 0), column_count_(static_cast<std::size_t>(width)),
      column_sum_(static_cast<std::size_t>(width)), column_error_(static_cast<std::size_t>(width)) {}

void ToneBox::read_columns(int end) {
  for (int c = read_; c < end; ++c) {
    int count = 0;
    double sum = 0;
    std::int64_t error = 0;
    for (int i = 0; i < radius_; ++i) {
      const int drawn = above_drawn_[static_cast<std::size_t>(i)][c] != 0;
      count += drawn;
      sum += drawn ? static_cast<double>(above_luminance_[static_cast<std::size_t>(i)][c]) : 0.0;
      error += drawn ? above_errors_[static_cast<std::size_t>(i)][c] : 0;
    }
    column_count_[static_cast<std::size_t>(c)] = count;
    column_sum_[static_cast<std::size_t>(c)] = sum;
    column_error_[static_cast<std::size_t>(c)] = error;
  }
  read_ = end;
}

void ToneBox::begin_row(RowSpan columns, const Row* above, const Row& row, std::int32_t* errors) {
  for (int i = 0; i < radius_; ++i) {
    const Row& r = above[i];
    above_drawn_[static_cast<std::size_t>(i)] = r.drawn ? r.drawn : nothing_drawn_.data();
    above_luminance_[static_cast<std::size_t>(i)] = r.drawn ? r.luminance : zero_luminance_.data();
    above_errors_[static_cast<std::size_t>(i)] = r.drawn && errors_on_ ? r.errors : zero_errors_.data();
  }
  row_ = row;
  errors_ = errors_on_ ? errors : nullptr;
  at_ = columns.first;
  read_ = std::max(0, at_ - radius_);
  count_ = 0;
  sum_ = 0;
  error_ = 0;
  read_above(at_);
  for (int c = std::max(0, at_ - radius_); c < read_; ++c) {
    count_ += column_count_[static_cast<std::size_t>(c)];
    sum_ += column_sum_[static_cast<std::size_t>(c)];
    error_ += column_error_[static_cast<std::size_t>(c)];
  }
  // Nothing of the row is drawn left of its first object column.
}

}  // namespace ss::synth::detail
