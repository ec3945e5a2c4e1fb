// The targeted search's scan-line sweep on several threads with exactly the sequential result
// (internal to ss_synth).
#pragma once

#include <functional>

namespace ss::synth::detail {

// Row y may draw column x once row y-1 has finished column x + reach (the patch half size), so
// every pixel sees the rows above finished and the rows below untouched over its whole
// neighbourhood, as in the sequential sweep. Rows go to the `threads` threads in turn; draw(t, y,
// x0, x1) draws row y's columns [x0, x1) on thread t (0 .. threads-1; 0 is the caller's). A waiting
// row waits on a Progress (progress.hpp). When cancellation is requested, or a draw throws, every
// thread stops at its next row (a thread that stops releases the row below it) and, once all have
// stopped, the draw's exception (the lowest thread's, when several throw) or ss::Cancelled is
// thrown here.
//
// SS_SYNTH_WAVEFRONT=lockstep in the environment (read at every call; for tests) runs the same
// draws on the calling thread, one column at a time, each as soon as the dependency allows: row y
// draws column x when row y-1 has finished exactly x + reach, and row y+1 is as far ahead as it may
// be. Every read beyond the reach the caller claims then sees what no sequential sweep would.
void scanline_wavefront(int width, int height, int reach, int threads,
                        const std::function<void(int thread, int y, int x0, int x1)>& draw);

// Whether SS_SYNTH_WAVEFRONT=lockstep is set (the silhouette pass's schedule reads it too).
bool lockstep_asked();

}  // namespace ss::synth::detail
