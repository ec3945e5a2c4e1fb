// Exact Euclidean distances to the nearest pixel of a kind (internal to ss_synth), for the coherent
// search's rim anchor (object pixels to the outside) and band guide (atlas pixels outside the disc
// to the disc). See the definitions at the top of coherent.cpp.
//
// The pixels of one kind with a pixel of the other kind among their 4 neighbours (the edge pixels)
// are listed row by row. The pixel of the kind nearest a pixel q of the other kind is one of them
// (its neighbour toward q is nearer q), so stamping squared distances from them gives exact
// distances. One thread: cv::distanceTransform ran on OpenCV's pool and cost more CPU than the
// sweep's use of it.
#pragma once

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "object_rows.hpp"
#include "ss/core/atlas.hpp"

namespace ss::synth::detail {

// A squared distance beyond the one asked for.
constexpr int kFar = std::numeric_limits<int>::max();

class EdgeList {
 public:
  // in(x, y): the pixel is of the kind (the predicate decides what lies beyond the image);
  // columns(y) = std::pair{lo, hi}, the columns of row y that may hold an edge pixel.
  template <class In, class Columns>
  EdgeList(int rows, In in, Columns columns) : row_start_(static_cast<std::size_t>(rows) + 1, 0) {
    for (int y = 0; y < rows; ++y) {
      row_start_[static_cast<std::size_t>(y)] = static_cast<int>(columns_.size());
      const auto [lo, hi] = columns(y);
      for (int x = lo; x <= hi; ++x) {
        if (in(x, y) && !(in(x - 1, y) && in(x + 1, y) && in(x, y - 1) && in(x, y + 1))) columns_.push_back(x);
      }
    }
    row_start_[static_cast<std::size_t>(rows)] = static_cast<int>(columns_.size());
  }

  // row[x] = min(row[x], e) for x in [lo, hi] and every edge pixel in rows y - reach .. y + reach
  // within `reach` columns, e its squared distance to (x, y), where e <= max_squared.
  void stamp_row(int y, int lo, int hi, int reach, int max_squared, int* row) const;

 private:
  std::vector<int> columns_;    // the edge pixels' columns, row-major
  std::vector<int> row_start_;  // row r's are columns_[row_start_[r] .. row_start_[r + 1])
};

// The rim anchor's e_q, one row at a time: the squared distance from each object pixel of a
// CV_8UC1 mask to the nearest image pixel outside the object (pixels beyond the image are not
// outside: the image's border is no edge), kFar where it exceeds `max_squared`. `reach` >=
// sqrt(max_squared) bounds the rows and columns searched. Memory: the edge list and one row.
class ObjectEdgeDistance {
 public:
  ObjectEdgeDistance(const cv::Mat& mask, const std::vector<RowSpan>& rows, int reach, int max_squared);
  // e_q of row y's object columns (index by x; other columns hold stale values); valid until the
  // next call.
  const int* row(int y);

 private:
  std::vector<RowSpan> rows_;
  int reach_, max_squared_;
  EdgeList edges_;  // the outside pixels beside the object
  std::vector<int> row_;
};

// B_a of the band guide: per pixel of the atlas image, CV_32F, 0 inside the disc (hypot in double
// <= radius), else float(sqrt) of the integer squared distance to the nearest disc pixel, or
// reach + 1 when that is beyond `reach` px.
cv::Mat distance_outside_disc(const StyleAtlas& atlas, int reach);

}  // namespace ss::synth::detail
