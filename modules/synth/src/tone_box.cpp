#include "tone_box.hpp"

#include <algorithm>

namespace ss::synth::detail {
namespace {

// The columns the sums keep: -R .. width + R.
std::size_t columns(int width, int radius) { return static_cast<std::size_t>(width) + 2 * radius + 1; }

}  // namespace

ToneBox::ToneBox(int width, int radius, bool errors)
    : width_(width), radius_(radius), errors_on_(errors), above_drawn_(static_cast<std::size_t>(radius)),
      above_luminance_(static_cast<std::size_t>(radius)), above_errors_(static_cast<std::size_t>(radius)),
      nothing_drawn_(static_cast<std::size_t>(width), 0), zero_luminance_(static_cast<std::size_t>(width), 0.f),
      zero_errors_(static_cast<std::size_t>(width), 0), column_count_(columns(width, radius), 0),
      column_sum_(columns(width, radius), 0.0), column_error_(columns(width, radius), 0) {}

void ToneBox::read_columns(int end) {
  // Row by row over the columns (so that the loops run in vectors); each column's sums still take
  // the rows in order.
  const int from = read_;
  int* const count = column_count_.data() + radius_;
  double* const sum = column_sum_.data() + radius_;
  std::int64_t* const error = column_error_.data() + radius_;
  for (int i = 0; i < std::max(radius_, 1); ++i) {
    // Row 0 sets the sums (0 + v = v: the luminances are >= +0); no rows: zeros.
    const bool first = i == 0, none = radius_ == 0;
    const std::uint8_t* const drawn = none ? nothing_drawn_.data() : above_drawn_[static_cast<std::size_t>(i)];
    const float* const luminance = none ? zero_luminance_.data() : above_luminance_[static_cast<std::size_t>(i)];
    const std::int32_t* const errors = none ? zero_errors_.data() : above_errors_[static_cast<std::size_t>(i)];
    if (first) {
      for (int c = from; c < end; ++c) {
        const bool d = drawn[c] != 0;
        count[c] = d ? 1 : 0;
        sum[c] = d ? static_cast<double>(luminance[c]) : 0.0;
        error[c] = d ? errors[c] : 0;
      }
    } else {
      for (int c = from; c < end; ++c) {
        const bool d = drawn[c] != 0;
        count[c] += d ? 1 : 0;
        sum[c] += d ? static_cast<double>(luminance[c]) : 0.0;
        error[c] += d ? errors[c] : 0;
      }
    }
  }
  read_ = end;
}

void ToneBox::begin_row(RowSpan columns, const Row* above, std::int32_t* errors) {
  for (int i = 0; i < radius_; ++i) {
    const Row& r = above[i];
    above_drawn_[static_cast<std::size_t>(i)] = r.drawn ? r.drawn : nothing_drawn_.data();
    above_luminance_[static_cast<std::size_t>(i)] = r.drawn ? r.luminance : zero_luminance_.data();
    above_errors_[static_cast<std::size_t>(i)] = r.drawn && errors_on_ ? r.errors : zero_errors_.data();
  }
  errors_ = errors_on_ ? errors : nullptr;
  at_ = columns.first;
  read_ = std::max(0, at_ - radius_);
  count_ = 0;
  sum_ = 0;
  error_ = 0;
  read_above(at_);
  for (int c = std::max(0, at_ - radius_); c < read_; ++c) {
    const std::size_t i = static_cast<std::size_t>(c + radius_);
    count_ += column_count_[i];
    sum_ += column_sum_[i];
    error_ += column_error_[i];
  }
  // Nothing of the row is drawn left of its first object column.
}

}  // namespace ss::synth::detail
