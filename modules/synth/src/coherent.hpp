// The coherent mode (Search::Coherent), beyond the paper: see coherent.cpp and the synth README,
// section "Beyond the paper". Internal to ss_synth; reached through ss::synth::synthesize.
#pragma once

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth::detail {

// Options, atlas and G-buffer already checked by synthesize(). `frame`: a frame of a sequence
// (synthesize_frame: Result::position and anchor are written), with the previous frame's
// `history` or, for the first, null.
Result synthesize_coherent(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, ResultImages images,
                           bool frame = false, const FrameHistory* history = nullptr);

}  // namespace ss::synth::detail
