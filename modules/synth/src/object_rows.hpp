// Where a mask's object lies in each row (internal to ss_synth): the coherent sweep and the units it
// uses loop over these columns only.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace ss::synth::detail {

// The first and last object column of a row; first > last when the row has none.
struct RowSpan {
  int first = 0, last = -1;
  bool empty() const { return first > last; }
};

// Per row of a CV_8UC1 mask (non-zero = object).
inline std::vector<RowSpan> object_rows(const cv::Mat& mask) {
  std::vector<RowSpan> rows(static_cast<std::size_t>(mask.rows));
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    int first = 0, last = mask.cols - 1;
    while (first <= last && !m[first]) ++first;
    while (last >= first && !m[last]) --last;
    rows[static_cast<std::size_t>(y)] = {first, last};
  }
  return rows;
}

}  // namespace ss::synth::detail
