// The atlas as the coherent search reads it (internal to ss_synth; the definitions are at the top of
// coherent.cpp): Y_a padded by the patch half size, the tone guides, the pairs (G_a, Y_a) and the
// candidate stamps in Y_a's padded layout (so that one index serves a candidate's test and its
// reads), and the band guide's B_a.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/atlas.hpp"
#include "ss/synth/options.hpp"
#include "plane.hpp"

namespace ss::synth::detail {

// The tone guide G_a: the atlas luminance blurred by a Gaussian of `sigma` px inside the disc only
// (normalised convolution with the disc mask, so the paper around the sphere does not bleed in);
// CV_32F, the atlas's size, 0 where the blurred mask is below 1e-4.
cv::Mat tone_guide(const StyleAtlas& atlas, double sigma);

struct AtlasTables {
  // `band_guide`: the silhouette pass runs with the band guide, so B_a is needed. A copy of
  // atlas_tables(): made once for an atlas and the options they read.
  AtlasTables(const StyleAtlas& atlas, const Options& o, bool band_guide);
  struct Make {};
  AtlasTables(const StyleAtlas& atlas, const Options& o, bool band_guide, Make);  // made here, not looked up

  Plane luminance;                        // Y_a, the paper's luminance beyond the atlas
  cv::Mat tone;                           // G_a (tone_sigma)
  cv::Mat feedback_tone;                  // G_f (feedback_sigma), or G_a when they agree or feedback is off
  std::vector<float> tone_and_luminance;  // (G_a, Y_a) at 2 i for Y_a index i, 0 beyond the atlas
  cv::Mat band_distance;                  // B_a, the atlas's size (empty without the band guide)
  std::ptrdiff_t stride;                  // Y_a's row stride
  std::ptrdiff_t origin;                  // Y_a index of atlas pixel (0, 0)
};

// The tables of `atlas` for these options: made on the first call, then kept (for the last few
// atlases and options, their pixels compared whole) and shared by the next calls, from any thread;
// a call while another makes the same tables waits for them. A sequence's frames and a batch's
// renders make them once, and a program can make them ahead (ss::synth::prepare) while it loads the
// G-buffer.
std::shared_ptr<const AtlasTables> atlas_tables(const StyleAtlas& atlas, const Options& o, bool band_guide);

// Which atlas pixels the current object pixel has taken as candidates, in Y_a's padded layout: the
// tick of the pixel that last took each, or kOutside beyond radius - 0.5 of the disc centre
// (coherence candidates lie up to the patch half size outside the atlas), which no tick reaches,
// so that one test rejects both. With them, for a `window` x `window` window, whether every one of
// its pixels lies inside (by the Y_a index of its top-left pixel).
class CandidateStamps {
 public:
  static constexpr std::uint32_t kOutside = 0xffffffffu;

  CandidateStamps(const StyleAtlas& atlas, const Plane& luminance, int window);
  // The next pixel's tick. After 2^32 - 2 pixels (100 MP x 43 passes) the stamps start again.
  std::uint32_t next() {
    if (++tick_ == kOutside) restart();
    return tick_;
  }
  std::uint32_t* data() { return stamps_.data(); }
  // 1 where the window whose top-left pixel has Y_a index i lies inside the disc, 0 elsewhere.
  const std::uint8_t* window_inside() const { return window_inside_.data(); }

 private:
  void restart();

  std::vector<std::uint32_t> stamps_;
  std::vector<std::uint8_t> window_inside_;
  std::uint32_t tick_ = 0;
};

}  // namespace ss::synth::detail
