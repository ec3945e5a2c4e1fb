// What the targeted and the coherent searches share (internal to ss_synth): the stage clock, the
// window centre, the patch weights and the setup of a run (the band, its silhouette starts and the
// result's first images).
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/inner_band.hpp"
#include "ss/core/round.hpp"
#include "ss/synth/options.hpp"
#include "clean_angles.hpp"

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
// Each coordinate is round_half_away(v) clamped to [lo, hi]; for lo <= v < hi (lo >= 0) that is the
// truncation plus one where the fraction (exact) is at least 0.5, without round_half_away's test.
inline int clamp_rounded(double v, int lo, int hi) {
  if (!(v >= lo && v < hi)) return static_cast<int>(std::clamp<long>(round_half_away(v), lo, hi));
  const int i = static_cast<int>(v);
  return i + (v - i >= 0.5 ? 1 : 0);
}
inline cv::Point clamp_centre(cv::Point2d p, int half_window, cv::Size atlas) {
  return {clamp_rounded(p.x, half_window, atlas.width - 1 - half_window),
          clamp_rounded(p.y, half_window, atlas.height - 1 - half_window)};
}

// The inner band's options as the synthesis's fields give them.
InnerBandOptions inner_band_options(const Options& o);

// The weight w(o) of patch offset (dx, dy): exp(-|o|^2 / (2 sigma^2)) (gaussian) or 1 (uniform),
// in double.
double patch_weight(const Options& o, int dx, int dy);

// A run's start. The G-buffer is the caller's, or a copy with the band recomputed when the
// silhouette pass runs and the band differs from options.band.
struct SweepSetup {
  const GBuffer* input = nullptr;
  GBuffer recomputed;                // empty unless the band was recomputed
  // The pixels the silhouette pass draws, in its order: the band outside the object, then the
  // inner band (draws_inner_contours), each nearest its edge first, ties in scan-line order.
  // None without the pass, and none when the atlas's surroundings have no clean angle.
  std::vector<cv::Point> band;
  std::vector<cv::Point2d> starts;   // their silhouette starts, at clean angles (band_start)
  std::vector<double> turns;         // the angle each start was turned by, radians (0 at clean angles)
  std::vector<float> distances;      // b_q: px outside the object, or from the occluding edge
  std::size_t inner_begin = 0;       // band[inner_begin...] is the inner band
  const GBuffer& gb() const { return recomputed.mask.empty() ? *input : recomputed; }
};

// The radius the band's copies start from (band_start): the centre of the disc's outermost ring of
// pixels, so that a band pixel b px outside the silhouette copies the atlas about b px outside it.
inline double band_rim_radius(const StyleAtlas& atlas) { return atlas.radius - 0.5; }

// The silhouette start of pixel q drawn from edge pixel s (the nearest object pixel of a band
// pixel, or the occluding edge pixel of an inner band pixel): d = unit(n_s.x, -n_s.y), or unit(q -
// s) where n_s has no screen part or points away from q (an inner band pixel only); when the angle
// of d is not clean (CleanAngles) d turns to the angle read instead and q - s turns with it; then
// center + (radius - 0.5) d + (q - s). For a band pixel at a clean angle: silhouette_start.
// `turn` (if given) is set to the angle d turned by, radians counter-clockwise on screen (0 at a
// clean angle): a search that compares neighbourhoods reads the output's turned as much.
cv::Point2d band_start(const StyleAtlas& atlas, const CleanAngles& clean, const cv::Vec3f& normal, cv::Point s,
                       cv::Point q, bool inner, double* turn = nullptr);

// Sets up a run and the result's first images. `draw_band`: the silhouette pass runs. `init`: the
// initial image, on the object the lit sphere (envmap) or random atlas pixels from options.seed
// (noise), on the band the atlas at each band pixel's silhouette start (envmap) or random pixels,
// the paper colour elsewhere (the inner band's pixels take the same as the band's). Writes
// res.object_pixels, coverage (object and band), source (none), rgb (the initial image) and, with
// `keep_initial`, initial (otherwise left empty).
// For the coherent search (which reads no object pixel before drawing it) `rgb` holds the paper
// colour on the object, and the object's lit sphere is drawn into `initial` alone (not at all
// without `keep_initial`): the search must not read `initial`. Every part runs on options.threads
// threads at most.
SweepSetup set_up_sweep(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, bool draw_band, Init init,
                        bool keep_initial, Result& res);

}  // namespace ss::synth::detail
