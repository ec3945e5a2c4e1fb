// The neighbourhood one coherent sweep compares (internal to ss_synth; the definitions are at the
// top of coherent.cpp): in pass 0 the finished half of the patch, in later passes every offset but
// the centre, in the definition's order (decreasing weight, then row-major); which of them a pixel
// compares, and their weights w' as lanes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ss/synth/options.hpp"
#include "coherent_kernels.hpp"

namespace ss::synth::detail {

class Neighbourhood {
 public:
  struct Tap {
    int dx, dy;
    float weight;  // float(w(o))
    int lane;      // (dy + P) * lanes per row + dx + P
  };
  // A pixel's compared taps (indices into taps()) and their weights w' as lanes (row dy + P, lane
  // dx + P; offsets not compared weigh 0).
  struct Compared {
    const int* taps;
    int count;
    const float* weights;
  };

  // For an output of `width` x `height` and Y_a rows `atlas_stride` apart.
  Neighbourhood(const Options& o, int pass, int width, int height, std::ptrdiff_t atlas_stride);

  int tap_count() const { return static_cast<int>(taps_.size()); }
  const Tap& tap(int j) const { return taps_[static_cast<std::size_t>(j)]; }
  // Per tap, its step in the W x H maps (drawn, sources): dy * width + dx.
  const std::ptrdiff_t* drawn_steps() const { return drawn_steps_.data(); }
  // Per tap, dy * atlas_stride + dx: the coherence candidate source(q + o) - o is Y_a index
  // source(q + o) - step.
  const std::ptrdiff_t* source_steps() const { return source_steps_.data(); }
  int rows() const { return rows_; }      // lane rows: pass 0 has none below q
  int chunks() const { return chunks_; }  // lane chunks per row

  // Before row y's pixels: `drawn_row` is the drawn map at (0, y) (1 where drawn, 0 elsewhere),
  // as the row's pixels will read it (the sweep's map holds what is drawn before any read).
  void begin_row(int y, const std::uint8_t* drawn_row);

  // The taps of pixel (x, y) of the row whose pixel lies in the image and is drawn; `drawn_at_q` is
  // the drawn map at q. Inside the image, where every tap's pixel is drawn (found for the whole row
  // by begin_row), all of them without a test per tap.
  Compared compared_at(int x, int y, const std::uint8_t* drawn_at_q) {
    if (every_tap_[static_cast<std::size_t>(x)]) return {all_taps_.data(), tap_count(), all_weights_.data()};
    return compare_each(x, y, drawn_at_q);
  }

 private:
  // A run of the drawn map from q holding offsets of the sweep.
  struct Span {
    std::ptrdiff_t offset;  // from q
    int length;
  };

  Compared compare_each(int x, int y, const std::uint8_t* drawn_at_q);

  int width_, height_, half_, rows_, chunks_;
  unsigned inner_width_, inner_height_;  // max(0, width - 2 half), the same for the height
  std::vector<Tap> taps_;
  std::vector<std::ptrdiff_t> drawn_steps_, source_steps_;
  std::vector<Span> spans_;
  std::vector<std::uint8_t> every_tap_;  // the row's: 1 where x is inside and every span drawn
  std::vector<int> all_taps_;       // 0, 1, ...: every tap compared
  std::vector<float> all_weights_;  // w' when every tap is compared
  std::vector<int> some_taps_;      // the current pixel's, when some are not
  std::vector<float> some_weights_;
};

}  // namespace ss::synth::detail
