// A feature plane (internal to ss_synth): `channels` floats per pixel of a width x height image,
// padded by `pad` pixels on every side with a fill value, so that a patch around any image pixel
// reads without bounds checks. Both searches keep their atlas and output features in one.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace ss::synth::detail {

struct Plane {
  int width = 0, height = 0, pad = 0, channels = 1;
  std::size_t row = 0;  // floats per padded row
  std::vector<float> data;

  // Rows are rounded up to whole 64-byte lines (so that threads drawing neighbouring rows share no
  // line but at its ends).
  static std::size_t row_floats(int width, int pad, int channels) {
    return (static_cast<std::size_t>(width + 2 * pad) * channels + 15) / 16 * 16;
  }
  // Slack at the end: lane code reads a patch row in whole 8-float chunks, up to 7 floats past it,
  // which at the last row would leave the array.
  static std::size_t floats(int width, int height, int pad, int channels) {
    return row_floats(width, pad, channels) * static_cast<std::size_t>(height + 2 * pad) + 8;
  }

  Plane(int width_, int height_, int pad_, int channels_, const float* fill)
      : width(width_), height(height_), pad(pad_), channels(channels_), row(row_floats(width_, pad_, channels_)),
        data(floats(width_, height_, pad_, channels_), fill[0]) {
    if (channels > 1) {
      for (int y = 0; y < height + 2 * pad; ++y) {
        float* r = data.data() + static_cast<std::size_t>(y) * row;
        for (int x = 0; x < width + 2 * pad; ++x) std::copy_n(fill, channels, r + static_cast<std::size_t>(x) * channels);
      }
    }
  }

  // One channel.
  Plane(int width_, int height_, int pad_, float fill) : Plane(width_, height_, pad_, 1, &fill) {}

  // Index of pixel (x, y)'s first channel, x and y from -pad.
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y + pad) * row + static_cast<std::size_t>(x + pad) * channels;
  }
  float* at(int x, int y) { return data.data() + index(x, y); }
  const float* at(int x, int y) const { return data.data() + index(x, y); }
};

}  // namespace ss::synth::detail
