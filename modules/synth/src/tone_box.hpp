// The tone box (internal to ss_synth): the sums over the feedback box that the coherent sweep's tone
// feedback and tone balance read, kept up to date as a scan-line sweep draws a row.
//
// The box of pixel (x, y) holds the drawn pixels in rows y - R .. y - 1, columns x - R .. x + R,
// and those of row y left of x (R = the radius). It gives their count, the double sum of their
// luminance and the sum of their tone errors (integers: 1/kErrorUnit levels, exact in any order).
// The luminances are floats of an 8-bit colour (0, or at least 0.114: multiples of 2^-27) and a box
// holds fewer than 2^14 of them, so their double sums are exact too, in any order: the box slides
// along the row, each column of the rows above entering at x + R and leaving after x - R.
//
// A row reads only what is finished before it: the rows above up to column x + R, its own pixels
// left of x. So rows can be drawn at once on several threads as a wavefront (each thread a box of
// its own), once the row above is past x + R.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "object_rows.hpp"

namespace ss::synth::detail {

class ToneBox {
 public:
  static constexpr double kErrorUnit = 4096.0;

  // A row of the output as the box reads it: drawn[x] != 0 where drawn, the luminance at
  // luminance[x] and (with the tone errors) the error at errors[x], read only where drawn. No row
  // (above the image): drawn = nullptr.
  struct Row {
    const std::uint8_t* drawn = nullptr;
    const float* luminance = nullptr;
    const std::int32_t* errors = nullptr;
  };

  // `errors`: keep the tone errors too (the tone balance); without them error_sum() is 0.
  ToneBox(int width, int radius, bool errors);
  // It points into its own columns: a move keeps their storage, a copy would not.
  ToneBox(ToneBox&&) = default;
  ToneBox& operator=(ToneBox&&) = default;
  ToneBox(const ToneBox&) = delete;
  ToneBox& operator=(const ToneBox&) = delete;

  // Before row y, whose object columns are `columns` (not empty): `above` holds rows y - R .. y - 1
  // (R of them), `row` is row y as it is drawn, and `errors` receives its tone errors (with them).
  void begin_row(RowSpan columns, const Row* above, const Row& row, std::int32_t* errors);

  // Row y's tone errors (with `errors`): write pixel x's when it is drawn.
  std::int32_t* errors() { return errors_; }

  // Reads the rows above up to column `last` + R (they must be finished there): the columns the
  // boxes of the row's pixels up to `last` take in. In batches, so that the loop over the rows
  // above runs apart from the pixels' work.
  void read_above(int last) {
    const int end = std::min(width_, last + radius_ + 1);
    if (end > read_) read_columns(end);
  }

  // Moves the box to pixel x of the row (x from the row's first object column on, never back,
  // and read_above(x) or further before): the row itself must be drawn left of x. Each step,
  // column at + 1 + R of the rows above comes in and column at - R leaves, and the row's own pixel
  // at comes in and at - R leaves.
  void move_to(int x) {
    if (at_ >= x) return;
    int count = count_;
    double sum = sum_;
    std::int64_t error = error_;
    if (x == at_ + 1) {  // the usual step, without a loop's set-up
      step(at_, count, sum, error);
    } else {
      for (int at = at_; at < x; ++at) step(at, count, sum, error);
    }
    at_ = x;
    count_ = count;
    sum_ = sum;
    error_ = error;
  }

  // The box of pixel x (after move_to(x)).
  int count([[maybe_unused]] int x) const { return count_; }
  double luminance_sum([[maybe_unused]] int x) const { return sum_; }
  std::int64_t error_sum([[maybe_unused]] int x) const { return error_; }

 private:
  // One step of move_to, from pixel at to at + 1, on the sums in registers (no stores: the
  // pointers stay in registers too). The columns' sums are padded with zero columns, so that
  // columns past either edge add nothing without a test; the row's own pixels add their values or
  // zeros by selects.
  [[gnu::always_inline]] void step(int at, int& count, double& sum, std::int64_t& error) const {
    const int in = at + 1 + radius_, out = at - radius_;
    count += columns_count_[in] - columns_count_[out];
    sum += columns_sum_[in];
    sum -= columns_sum_[out];
    error += columns_error_[in] - columns_error_[out];
    if (out >= 0) {
      const bool d = row_.drawn[out] != 0;
      count -= d ? 1 : 0;
      sum -= d ? static_cast<double>(row_.luminance[out]) : 0.0;
      error -= d ? row_errors_[out] : 0;
    }
    const bool d = row_.drawn[at] != 0;
    count += d ? 1 : 0;
    sum += d ? static_cast<double>(row_.luminance[at]) : 0.0;
    error += d ? row_errors_[at] : 0;
  }

  void read_columns(int end);  // the columns read_ .. end - 1 of the rows above
  int width_, radius_;
  bool errors_on_;
  // Rows y - R .. y - 1: their drawn maps, luminances and errors.
  std::vector<const std::uint8_t*> above_drawn_;
  std::vector<const float*> above_luminance_;
  std::vector<const std::int32_t*> above_errors_;
  // The row above the image, and zeros where it is read (so that every read has a row to read).
  std::vector<std::uint8_t> nothing_drawn_;
  std::vector<float> zero_luminance_;
  std::vector<std::int32_t> zero_errors_;
  Row row_;  // row y
  // Per column, its sums over the rows above, read up to column read_ (exclusive); column c at
  // c + pad_, with pad_ zero columns on either side (the box's reach past the image's edges).
  int pad_;
  std::vector<int> column_count_;
  std::vector<double> column_sum_;
  std::vector<std::int64_t> column_error_;
  const int* columns_count_;  // column 0 of each (column_count_ + pad_, ...)
  const double* columns_sum_;
  const std::int64_t* columns_error_;
  const std::int32_t* row_errors_ = nullptr;  // row y's errors, or zeros
  int read_ = 0;
  std::int32_t* errors_ = nullptr;
  int at_ = 0;  // the pixel whose box the sums hold
  int count_ = 0;
  double sum_ = 0;
  std::int64_t error_ = 0;
};

}  // namespace ss::synth::detail
