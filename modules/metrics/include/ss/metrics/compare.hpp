// Everything a stylisation experiment measures, in one call: an output against a reference,
// inside the object and in the silhouette band separately.
#pragma once

#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ss/core/gbuffer.hpp"
#include "ss/metrics/fidelity.hpp"
#include "ss/metrics/patch_distance.hpp"
#include "ss/metrics/source_map.hpp"
#include "ss/metrics/texture.hpp"
#include "ss/metrics/tone.hpp"

namespace ss::metrics {

struct CompareOptions {
  ToneOptions tone;
  TextureOptions texture;
  PatchDistanceOptions patches;
  SsimOptions ssim;

  void check() const;
};

struct RegionScores {
  std::int64_t pixels = 0;
  double tone_error = 0;            // tone_error(): mean |blurred luminance difference|, 0..255
  double darkening = 0;             // darkening(): mean of how much darker than the truth, blurred, 0..255
  double band_energy_distance = 0;  // texture_distance().band_energy
  double orientation_distance = 0;  // texture_distance().orientation
  double patch_distance = 0;        // sliced_wasserstein() over patches, luminance levels
  double psnr = 0;                  // dB
  double ssim = 0;
  std::optional<SourceStats> source;  // when a source map was given
};

struct Scores {
  RegionScores object;  // inside gb.mask
  RegionScores band;    // the silhouette band (gb.nearest set); pixels = 0 and NaN scores when band = 0
};

// `out` and `truth` are RGB images (CV_8UC3, or CV_32FC3 in [0, 1]) of the G-buffer's size; the
// G-buffer needs its mask and band (gbuffer_from_normals and load_gbuffer fill both).
Scores compare(const cv::Mat& out, const cv::Mat& truth, const GBuffer& gb,
               const CompareOptions& options = {});
// With the output's source map (CV_32SC2) and, optionally, the atlas domain for atlas_share.
Scores compare(const cv::Mat& out, const cv::Mat& truth, const GBuffer& gb, const cv::Mat& source,
               const cv::Mat& atlas_domain, const CompareOptions& options = {});

// {"object": {...}, "band": {...}} with the field names above; NaN and inf become null.
nlohmann::json to_json(const Scores& scores);
nlohmann::json to_json(const RegionScores& scores);

}  // namespace ss::metrics
