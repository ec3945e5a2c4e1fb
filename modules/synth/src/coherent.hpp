// The coherent mode (Search::Coherent), beyond the paper: see coherent.cpp and the synth README,
// section "Beyond the paper". Internal to ss_synth; reached through ss::synth::synthesize.
#pragma once

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"

namespace ss::synth::detail {

// The tone guide G_a: the atlas luminance blurred by a Gaussian of `sigma` px inside the disc only
// (normalised convolution with the disc mask, so the paper around the sphere does not bleed in);
// CV_32F, the atlas's size, 0 where the blurred mask is below 1e-4.
cv::Mat tone_guide(const StyleAtlas& atlas, double sigma);

// Options, atlas and G-buffer already checked by synthesize().
Result synthesize_coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o);

}  // namespace ss::synth::detail
