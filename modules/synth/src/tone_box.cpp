#include "tone_box.hpp"

#include <algorithm>

namespace ss::synth::detail {

ToneBox::ToneBox(int width, int radius, bool errors)
    : width_(width), radius_(radius), errors_on_(errors), above_(static_cast<std::size_t>(radius)),
      columns_(static_cast<std::size_t>(width)) {}

ToneBox::Column ToneBox::above_column(int c) const {
  Column s;
  for (const Row& r : above_) {
    if (!r.drawn || !r.drawn[c]) continue;
    s.count += 1;
    s.sum += static_cast<double>(r.luminance[c]);
    if (errors_on_) s.error += r.errors[c];
  }
  return s;
}

void ToneBox::enter(int c) {
  if (c < 0 || c >= width_) return;
  const Column s = above_column(c);
  columns_[static_cast<std::size_t>(c)] = s;
  count_ += s.count;
  sum_ += s.sum;
  error_ += s.error;
}

void ToneBox::leave(int c) {
  if (c < 0 || c >= width_) return;
  const Column& s = columns_[static_cast<std::size_t>(c)];
  count_ -= s.count;
  sum_ -= s.sum;
  error_ -= s.error;
}

void ToneBox::own(int c, int sign) {
  if (c < 0 || !row_.drawn[c]) return;
  count_ += sign;
  sum_ += sign * static_cast<double>(row_.luminance[c]);
  if (errors_on_) error_ += sign * static_cast<std::int64_t>(errors_[c]);
}

void ToneBox::step() {
  enter(at_ + 1 + radius_);
  leave(at_ - radius_);
  own(at_, 1);
  own(at_ - radius_, -1);
  ++at_;
}

void ToneBox::begin_row(RowSpan columns, const Row* above, const Row& row, std::int32_t* errors) {
  std::copy_n(above, radius_, above_.begin());
  row_ = row;
  errors_ = errors_on_ ? errors : nullptr;
  at_ = columns.first;
  count_ = 0;
  sum_ = 0;
  error_ = 0;
  for (int c = at_ - radius_; c <= at_ + radius_; ++c) enter(c);
  // Nothing of the row is drawn left of its first object column.
}

}  // namespace ss::synth::detail
