// ss::synth::synthesize and synthesize_frame: the checks at the door, then the search the options
// name (targeted.cpp, coherent.cpp). silhouette_start and band_order are in sweep_setup.cpp.
#include "ss/synth/synth.hpp"

#include <algorithm>
#include <string>

#include "ss/core/check.hpp"
#include "ss/core/inner_band.hpp"
#include "ss/core/rim_ink.hpp"
#include "coherent.hpp"
#include "coherent_atlas.hpp"
#include "sweep_setup.hpp"
#include "targeted.hpp"

namespace ss::synth {

namespace {

// The checks at the door of both entry points.
void check_call(const StyleAtlas& atlas, const GBuffer& gb, const Options& o) {
  o.check();
  if (o.search == Search::FullFlann || o.search == Search::FullExact) {
    fail_arg("search", to_display(to_string(o.search)),
             "targeted or envmap here; full-image analogies run through ss::analogy::synthesize");
  }
  atlas.check();
  gb.check();
  const int amin = std::min(atlas.rgb.cols, atlas.rgb.rows);
  check_arg(o.window <= amin, "window", o.window,
            "at most the atlas's smaller side, " + std::to_string(amin) + " px");
}

}  // namespace

void prepare(const StyleAtlas& atlas, const Options& o) {
  o.check();
  // The tables as a call with a silhouette band asks for them (coherent.cpp's SweepState).
  if (o.search == Search::Coherent) detail::atlas_tables(atlas, o, o.silhouette && o.band_guide > 0);
}

bool draws_inner_contours(const StyleAtlas& atlas, const Options& o) {
  o.check();
  const bool pass = o.silhouette && (o.search == Search::Coherent || o.search == Search::Targeted);
  if (!pass || o.inner_contours == InnerContours::Off) return false;
  if (o.inner_contours == InnerContours::On) return true;
  // The inner band's copies start at the band's rim radius and reach inner_band px from there.
  const double reach = detail::band_rim_radius(atlas) - atlas.radius + o.inner_band;
  return rim_ink(atlas, std::clamp(reach, 0.0, static_cast<double>(atlas.margin))).inked;
}

void prepare(GBuffer& gb, const StyleAtlas& atlas, const Options& o) {
  if (!draws_inner_contours(atlas, o)) return;  // checks o
  gb.inner = std::make_shared<const InnerBand>(compute_inner_band(gb, detail::inner_band_options(o)));
}

Result synthesize(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, ResultImages images) {
  check_call(atlas, gb, o);
  if (o.search == Search::Coherent) return detail::synthesize_coherent(atlas, gb, o, images);
  return detail::synthesize_targeted(atlas, gb, o, images);
}

Result synthesize_frame(const StyleAtlas& atlas, const GBuffer& gb, const Options& o, const FrameHistory* history,
                        ResultImages images) {
  check_call(atlas, gb, o);
  if (o.search == Search::Coherent && o.temporal) {
    return detail::synthesize_coherent(atlas, gb, o, images, true, history);
  }
  // Drawn on its own, with nothing to carry: every copy stands for its atlas pixel's centre.
  Result res = o.search == Search::Coherent ? detail::synthesize_coherent(atlas, gb, o, images)
                                            : detail::synthesize_targeted(atlas, gb, o, images);
  res.source.convertTo(res.position, CV_32FC2);
  res.anchor = cv::Mat(res.source.size(), CV_32FC2, cv::Scalar(-1, -1));
  return res;
}

}  // namespace ss::synth
