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
// left of x, which the box takes in as they are drawn (each joins the sums at once, and its
// column's sums, which leave the box with it). So rows can be drawn at once on several threads as a wavefront (each thread a box of
// its own), once the row above is past x + R.
#pragma once

#include <algorithm>
#include <cstddef>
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

  // Before row y, whose object columns are `columns` (not empty): `above` holds rows y - R .. y - 1
  // (R of them), and `errors` receives row y's tone errors (with them).
  void begin_row(RowSpan columns, const Row* above, std::int32_t* errors);

  // Pixel x of the row, the box's pixel, is drawn with this luminance and tone error (the error
  // is left out without the errors): it joins the sums of the boxes after it, and goes to the row's
  // errors.
  void draw(int x, float luminance, std::int32_t error) {
    const std::size_t c = static_cast<std::size_t>(x + radius_);
    count_ += 1;
    sum_ += static_cast<double>(luminance);
    column_count_[c] += 1;
    column_sum_[c] += static_cast<double>(luminance);
    if (errors_on_) {
      error_ += error;
      column_error_[c] += error;
      errors_[x] = error;
    }
  }

  // Reads the rows above up to column `last` + R (they must be finished there): the columns the
  // boxes of the row's pixels up to `last` take in. In batches, so that the loop over the rows
  // above runs apart from the pixels' work.
  void read_above(int last) {
    const int end = std::min(width_, last + radius_ + 1);
    if (end > read_) read_columns(end);
  }

  // Moves the box to pixel x of the row (x from the row's first object column on, never back,
  // and read_above(x) or further before): the row's pixels left of x drawn, through draw(). Each
  // step, column at + 1 + R comes in and column at - R leaves, with the row's pixel in it (the
  // columns beyond the image hold zeros).
  void move_to(int x) {
    if (at_ >= x) return;
    // Locals: the sums' stores would otherwise reload every pointer (they might alias).
    const int* const column_count = column_count_.data() + radius_;
    const double* const column_sum = column_sum_.data() + radius_;
    const std::int64_t* const column_error = column_error_.data() + radius_;
    int count = count_;
    double sum = sum_;
    std::int64_t error = error_;
    for (int at = at_; at < x; ++at) {
      const int in = at + 1 + radius_, out = at - radius_;
      count += column_count[in] - column_count[out];
      sum += column_sum[in];
      sum -= column_sum[out];
      error += column_error[in] - column_error[out];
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
  // Per column from -R to width + R, its sums over the rows above and the row's pixel once drawn,
  // read up to column read_ (exclusive); 0 beyond the image.
  std::vector<int> column_count_;
  std::vector<double> column_sum_;
  std::vector<std::int64_t> column_error_;
  int read_ = 0;
  std::int32_t* errors_ = nullptr;
  int at_ = 0;  // the pixel whose box the sums hold
  int count_ = 0;
  double sum_ = 0;
  std::int64_t error_ = 0;
};

}  // namespace ss::synth::detail
