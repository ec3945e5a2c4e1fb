#include "ss/metrics/compare.hpp"

#include <cmath>

#include "ss/core/check.hpp"
#include "ss/core/image.hpp"
#include "ss/metrics/region.hpp"

namespace ss::metrics {

void CompareOptions::check() const {
  tone.check();
  texture.check();
  patches.check();
  ssim.check();
}

namespace {

RegionScores score_region(const cv::Mat& out, const cv::Mat& truth, const cv::Mat& region,
                          const cv::Mat* source, const cv::Mat& domain, const CompareOptions& o) {
  RegionScores r;
  r.pixels = cv::countNonZero(region);
  r.tone_error = tone_error(out, truth, region, o.tone);
  r.darkening = darkening(out, truth, region, o.tone);
  const TextureDistance t = texture_distance(out, truth, region, o.texture);
  r.band_energy_distance = r.pixels ? t.band_energy : std::nan("");
  r.orientation_distance = r.pixels ? t.orientation : std::nan("");
  r.patch_distance = sliced_wasserstein(out, region, truth, region, o.patches);
  r.psnr = psnr(out, truth, region);
  r.ssim = ssim(out, truth, region, o.ssim);
  if (source) r.source = source_stats(*source, out, region, domain);
  return r;
}

Scores compare_impl(const cv::Mat& out, const cv::Mat& truth, const GBuffer& gb, const cv::Mat* source,
                    const cv::Mat& domain, const CompareOptions& options) {
  options.check();
  check_arg(out.size() == gb.size(), "out size", out.size(), "the G-buffer's size " + to_display(gb.size()));
  check_arg(truth.size() == gb.size(), "truth size", truth.size(), "the G-buffer's size " + to_display(gb.size()));
  const cv::Mat object = object_region(gb), band = band_region(gb);
  check_arg(out.type() == truth.type(), "truth type", truth.type(), "out's type");
  Scores s;
  s.object = score_region(out, truth, object, source, domain, options);
  s.band = score_region(out, truth, band, source, domain, options);
  return s;
}

nlohmann::json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

}  // namespace

Scores compare(const cv::Mat& out, const cv::Mat& truth, const GBuffer& gb, const CompareOptions& options) {
  return compare_impl(out, truth, gb, nullptr, cv::Mat(), options);
}

Scores compare(const cv::Mat& out, const cv::Mat& truth, const GBuffer& gb, const cv::Mat& source,
               const cv::Mat& atlas_domain, const CompareOptions& options) {
  check_image(source, "source", CV_32SC2);
  check_arg(source.size() == gb.size(), "source size", source.size(), "the G-buffer's size " + to_display(gb.size()));
  return compare_impl(out, truth, gb, &source, atlas_domain, options);
}

nlohmann::json to_json(const RegionScores& r) {
  nlohmann::json j = {
      {"pixels", r.pixels},
      {"tone_error", number(r.tone_error)},
      {"darkening", number(r.darkening)},
      {"band_energy_distance", number(r.band_energy_distance)},
      {"orientation_distance", number(r.orientation_distance)},
      {"patch_distance", number(r.patch_distance)},
      {"psnr", number(r.psnr)},
      {"ssim", number(r.ssim)},
  };
  if (r.source) {
    const SourceStats& s = *r.source;
    j["source"] = {
        {"pixels", s.pixels},
        {"mean_run_length", number(s.mean_run_length)},
        {"atlas_share", number(s.atlas_share)},
        {"coherent_pairs", s.coherent_pairs},
        {"seam_pairs", s.seam_pairs},
        {"coherent_jump", number(s.coherent_jump)},
        {"seam_jump", number(s.seam_jump)},
        {"seam_contrast", number(s.seam_contrast)},
    };
  }
  return j;
}

nlohmann::json to_json(const Scores& s) { return {{"object", to_json(s.object)}, {"band", to_json(s.band)}}; }

}  // namespace ss::metrics
