// The targeted search's scan-line sweep on several threads with exactly the sequential result
// (internal to ss_synth).
#pragma once

#include <functional>

namespace ss::synth::detail {

// Row y may draw column x once row y-1 has finished column x + reach (the patch half size), so
// every pixel sees the rows above finished and the rows below untouched over its whole
// neighbourhood, as in the sequential sweep. Rows go to the `threads` threads in turn; draw(t, y,
// x0, x1) draws row y's columns [x0, x1) on thread t (0 .. threads-1; 0 is the caller's). Throws
// ss::Cancelled once every thread has stopped when cancellation was requested.
void scanline_wavefront(int width, int height, int reach, int threads,
                        const std::function<void(int thread, int y, int x0, int x1)>& draw);

}  // namespace ss::synth::detail
