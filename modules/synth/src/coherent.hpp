// The coherent mode (Search::Coherent), beyond the paper: see coherent.cpp and the synth README,
// section "Beyond the paper". Internal to ss_synth; reached through ss::synth::synthesize.
#pragma once

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"

namespace ss::synth::detail {

// Options, atlas and G-buffer already checked by synthesize().
Result synthesize_coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o);

}  // namespace ss::synth::detail
