// The tone shift's fraction t_q per object pixel (internal to ss_synth; the definition is at the top
// of coherent.cpp): tone_shift, rising to 1 where c_q sweeps the atlas faster than shift_speed.
#pragma once

#include <vector>

#include "ss/core/gbuffer.hpp"
#include "ss/synth/options.hpp"
#include "object_rows.hpp"

namespace ss::synth::detail {

// t_q per pixel of the G-buffer, row-major, for c_q = centre + normal_scale (n_x, -n_y); empty when
// it is tone_shift everywhere (shift_speed 0, or no pixel's c_q moves faster than shift_speed).
// Rows in bands on `threads` threads (the same values at any count).
std::vector<float> shift_fractions(const GBuffer& gb, const Options& o, double normal_scale,
                                   const std::vector<RowSpan>& rows, int threads = 1);

}  // namespace ss::synth::detail
