// What the targeted and the coherent searches share (internal to ss_synth): the stage clock, the
// window centre, the patch weights and the setup of a run (the band, its silhouette starts and the
// result's first images).
#pragma once

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/round.hpp"
#include "ss/synth/options.hpp"

namespace ss::synth::detail {

// Wall time since construction, in ms: the stage times of Result.
class Stopwatch {
 public:
  double ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

// The window centre for a point p of the atlas: the pixel nearest p (rounded half away from zero,
// as std::lround), moved inward just enough that a window of half size `half_window` lies inside
// the atlas image.
inline cv::Point clamp_centre(cv::Point2d p, int half_window, cv::Size atlas) {
  const long x = round_half_away(p.x), y = round_half_away(p.y);
  return {static_cast<int>(std::clamp<long>(x, half_window, atlas.width - 1 - half_window)),
          static_cast<int>(std::clamp<long>(y, half_window, atlas.height - 1 - half_window))};
}

// Options::threads as a count: 0 = the machine's cores.
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(cores);
}

// The weight w(o) of patch offset (dx, dy): exp(-|o|^2 / (2 sigma^2)) (gaussian) or 1 (uniform),
// in double.
double patch_weight(const Options& o, int dx, int dy);

// A run's start. The G-buffer is the caller's, or a copy with the band recomputed when the
// silhouette pass runs and the band differs from options.band.
struct SweepSetup {
  const GBuffer* input = nullptr;
  GBuffer recomputed;                // empty unless the band was recomputed
  std::vector<cv::Point> band;       // band pixels in the silhouette pass's order (none without it)
  std::vector<cv::Point2d> starts;   // their silhouette starts
  const GBuffer& gb() const { return recomputed.mask.empty() ? *input : recomputed; }
};

// Sets up a run and the result's first images. `draw_band`: the silhouette pass runs. `init`: the
// initial image, on the object the lit sphere (envmap) or random atlas pixels from options.seed
// (noise), on the band the atlas at each band pixel's silhouette start (envmap) or random pixels,
// the paper colour elsewhere. Writes res.object_pixels, initial, coverage (object and band),
// source (none) and rgb (the initial image).
SweepSetup set_up_sweep(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, bool draw_band, Init init,
                        Result& res);

}  // namespace ss::synth::detail
