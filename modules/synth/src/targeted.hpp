// The paper's targeted search (Search::Targeted), and with Search::Envmap the initial image alone
// (internal to ss_synth; reached through ss::synth::synthesize). The definitions are in synth.hpp.
#pragma once

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"
#include "ss/synth/synth.hpp"

namespace ss::synth::detail {

// Options, atlas and G-buffer already checked by synthesize().
Result synthesize_targeted(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, ResultImages images);

}  // namespace ss::synth::detail
