// The coherent mode (Search::Coherent), beyond the paper: see coherent.cpp and the synth README,
// section "Beyond the paper". Internal to ss_synth; reached through ss::synth::synthesize.
#pragma once

#include <algorithm>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"

namespace ss::synth::detail {

// The tone guide G_a: the atlas luminance blurred by a Gaussian of `sigma` px inside the disc only
// (normalised convolution with the disc mask, so the paper around the sphere does not bleed in);
// CV_32F, the atlas's size, 0 where the blurred mask is below 1e-4.
cv::Mat tone_guide(const StyleAtlas& atlas, double sigma);

// A bilinear read at p (clamped to the image) of continuous CV_32F images of one size: the taps
// and weights are found once for the tone guide and the feedback guide.
struct Bilinear {
  int i00, i01, i10, i11;
  double ax, ay;
  Bilinear(int cols, int rows, cv::Point2d p) {
    const double x = std::clamp(p.x, 0.0, cols - 1.0), y = std::clamp(p.y, 0.0, rows - 1.0);
    const int x0 = std::min(static_cast<int>(x), cols - 2 < 0 ? 0 : cols - 2);
    const int y0 = std::min(static_cast<int>(y), rows - 2 < 0 ? 0 : rows - 2);
    const int x1 = std::min(x0 + 1, cols - 1), y1 = std::min(y0 + 1, rows - 1);
    ax = x - x0;
    ay = y - y0;
    i00 = y0 * cols + x0;
    i01 = y0 * cols + x1;
    i10 = y1 * cols + x0;
    i11 = y1 * cols + x1;
  }
  float of(const cv::Mat& f) const {
    const float* d = f.ptr<float>();
    const double top = (1 - ax) * d[i00] + ax * d[i01];
    const double bot = (1 - ax) * d[i10] + ax * d[i11];
    return static_cast<float>((1 - ay) * top + ay * bot);
  }
};

// Options, atlas and G-buffer already checked by synthesize().
Result synthesize_coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o);

}  // namespace ss::synth::detail
