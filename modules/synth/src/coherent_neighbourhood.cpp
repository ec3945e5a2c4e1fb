#include "coherent_neighbourhood.hpp"

#include <algorithm>

#include "sweep_setup.hpp"

namespace ss::synth::detail {

Neighbourhood::Neighbourhood(const Options& o, int pass, int width, int height, std::ptrdiff_t atlas_stride)
    : width_(width), height_(height), half_(o.patch / 2), rows_(pass == 0 ? o.patch / 2 + 1 : o.patch),
      chunks_((o.patch + kLanes - 1) / kLanes),
      inner_width_(static_cast<unsigned>(std::max(0, width - 2 * (o.patch / 2)))),
      inner_height_(static_cast<unsigned>(std::max(0, height - 2 * (o.patch / 2)))) {
  const int P = half_, L = chunks_ * kLanes;
  // The offsets row-major, then in decreasing weight.
  struct Offset {
    int dx, dy;
    double weight;
  };
  std::vector<Offset> offsets;
  for (int dy = -P; dy <= P; ++dy) {
    for (int dx = -P; dx <= P; ++dx) {
      const bool finished_half = dy < 0 || (dy == 0 && dx < 0);
      if (pass == 0 ? finished_half : dx != 0 || dy != 0) offsets.push_back({dx, dy, patch_weight(o, dx, dy)});
    }
  }
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) { return a.weight > b.weight; });
  float sum = 0;
  for (const Offset& of : offsets) sum += static_cast<float>(of.weight);
  all_weights_.assign(static_cast<std::size_t>(o.patch) * L, 0.f);
  for (const Offset& of : offsets) {
    const int lane = (of.dy + P) * L + of.dx + P;
    taps_.push_back({of.dx, of.dy, static_cast<float>(of.weight), lane});
    drawn_steps_.push_back(static_cast<std::ptrdiff_t>(of.dy) * width + of.dx);
    source_steps_.push_back(static_cast<std::ptrdiff_t>(of.dy) * atlas_stride + of.dx);
    all_weights_[static_cast<std::size_t>(lane)] = static_cast<float>(of.weight) * (1.f / sum);
  }
  all_taps_.resize(taps_.size());
  for (std::size_t i = 0; i < all_taps_.size(); ++i) all_taps_[i] = static_cast<int>(i);
  some_taps_.resize(taps_.size());
  some_weights_.assign(all_weights_.size(), 0.f);
  // The spans that hold every offset of the sweep (pass 0: the rows above q and q's left; later:
  // the whole patch, q included, drawn since pass 0): all drawn => every offset compared.
  for (int dy = -P; dy <= (pass == 0 ? 0 : P); ++dy) {
    const int length = pass == 0 && dy == 0 ? P : o.patch;
    if (length == 0) continue;
    spans_.push_back({static_cast<std::ptrdiff_t>(dy) * width - P, length});
  }
  every_tap_.assign(static_cast<std::size_t>(std::max(0, width)), 0);
}

void Neighbourhood::begin_row(int y, const std::uint8_t* drawn_row) {
  // Inside: half <= x < width - half, and the same for y; there the and of the spans' bytes, in
  // loops over the row (which run in vectors).
  std::uint8_t* every = every_tap_.data();
  std::fill(every_tap_.begin(), every_tap_.end(), std::uint8_t{0});
  if (static_cast<unsigned>(y - half_) >= inner_height_ || inner_width_ == 0) return;
  const int x0 = half_, x1 = width_ - half_;
  std::fill(every + x0, every + x1, std::uint8_t{1});
  for (const Span& span : spans_) {
    for (int i = 0; i < span.length; ++i) {
      const std::uint8_t* d = drawn_row + span.offset + i;
      for (int x = x0; x < x1; ++x) every[x] &= d[x];
    }
  }
}

Neighbourhood::Compared Neighbourhood::compare_each(int x, int y, const std::uint8_t* drawn_at_q) {
  const bool interior = static_cast<unsigned>(x - half_) < inner_width_ &&
                        static_cast<unsigned>(y - half_) < inner_height_;
  const int T = tap_count();
  int n = 0;
  for (int j = 0; j < T; ++j) {
    const Tap& t = taps_[static_cast<std::size_t>(j)];
    if (!interior) {
      const int nx = x + t.dx, ny = y + t.dy;
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
    }
    if (!drawn_at_q[drawn_steps_[static_cast<std::size_t>(j)]]) continue;
    some_taps_[static_cast<std::size_t>(n++)] = j;
  }
  if (n == T) return {some_taps_.data(), n, all_weights_.data()};
  std::fill_n(some_weights_.begin(), rows_ * chunks_ * kLanes, 0.f);
  float sum = 0;
  for (int i = 0; i < n; ++i) sum += taps_[static_cast<std::size_t>(some_taps_[i])].weight;
  const float inv = sum > 0 ? 1.f / sum : 0.f;
  for (int i = 0; i < n; ++i) {
    const Tap& t = taps_[static_cast<std::size_t>(some_taps_[i])];
    some_weights_[static_cast<std::size_t>(t.lane)] = t.weight * inv;
  }
  return {some_taps_.data(), n, some_weights_.data()};
}

}  // namespace ss::synth::detail
