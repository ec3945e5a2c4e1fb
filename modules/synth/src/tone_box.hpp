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
  // (R of them), `row` is row y as it is drawn, and `errors` receives its tone errors (with them).
  void begin_row(RowSpan columns, const Row* above, const Row& row, std::int32_t* errors);

  // Row y's tone errors (with `errors`): write pixel x's when it is drawn.
  std::int32_t* errors() { return errors_; }

  // Moves the box to pixel x of the row (x from the row's first object column on, never back):
  // the rows above must be finished up to column x + R, the row itself left of x.
  void move_to(int x) {
    while (at_ < x) step();
  }

  // The box of pixel x (after move_to(x)).
  int count([[maybe_unused]] int x) const { return count_; }
  double luminance_sum([[maybe_unused]] int x) const { return sum_; }
  std::int64_t error_sum([[maybe_unused]] int x) const { return error_; }

 private:
  struct Column {
    int count = 0;
    double sum = 0;
    std::int64_t error = 0;
  };
  // Column c of the rows above, as it enters the box.
  Column above_column(int c) const;
  void enter(int c);  // column c of the rows above
  void leave(int c);
  void own(int c, int sign);  // pixel c of the row itself
  void step();                // from the box of at_ to that of at_ + 1

  int width_, radius_;
  bool errors_on_;
  std::vector<Row> above_;       // rows y - R .. y - 1
  Row row_;                      // row y
  std::vector<Column> columns_;  // per column, its sums over the rows above while in the box
  std::int32_t* errors_ = nullptr;
  int at_ = 0;  // the pixel whose box the sums hold
  int count_ = 0;
  double sum_ = 0;
  std::int64_t error_ = 0;
};

}  // namespace ss::synth::detail
