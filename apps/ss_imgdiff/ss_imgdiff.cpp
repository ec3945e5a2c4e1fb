// ss_imgdiff: the stylisation measures of ss::metrics between an output and a reference, inside
// an object mask and in its silhouette band, as a table or JSON.
//
//   ss_imgdiff out.png truth.png --mask mask.png
//   ss_imgdiff out.png truth.png --mask mask.png --band 10 --source out_source.png --atlas style.json --json
//
// Flags carry the names of ss::metrics::CompareOptions fields (tone_sigma = tone.sigma, ...).
// Exit codes: 0 ok, 1 bad arguments, 2 bad input, 3 interrupted/other.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/check.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/image_io.hpp"
#include "ss/metrics/metrics.hpp"

namespace {

void on_signal(int) { std::_Exit(3); }

std::string cell(double v, int precision = 4) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

void row(const std::string& name, const std::string& object, const std::string& band) {
  std::printf("%-22s %14s %14s\n", name.c_str(), object.c_str(), band.c_str());
}

void print_table(const ss::metrics::Scores& s) {
  using ss::metrics::RegionScores;
  row("measure", "object", "band");
  row("pixels", std::to_string(s.object.pixels), std::to_string(s.band.pixels));
  row("tone_error", cell(s.object.tone_error), cell(s.band.tone_error));
  row("band_energy_distance", cell(s.object.band_energy_distance), cell(s.band.band_energy_distance));
  row("orientation_distance", cell(s.object.orientation_distance), cell(s.band.orientation_distance));
  row("patch_distance", cell(s.object.patch_distance), cell(s.band.patch_distance));
  row("psnr", cell(s.object.psnr, 2), cell(s.band.psnr, 2));
  row("ssim", cell(s.object.ssim), cell(s.band.ssim));
  if (s.object.source) {
    const auto& o = *s.object.source;
    const auto& b = *s.band.source;
    row("source.pixels", std::to_string(o.pixels), std::to_string(b.pixels));
    row("mean_run_length", cell(o.mean_run_length, 2), cell(b.mean_run_length, 2));
    row("atlas_share", cell(o.atlas_share), cell(b.atlas_share));
    row("coherent_jump", cell(o.coherent_jump), cell(b.coherent_jump));
    row("seam_jump", cell(o.seam_jump), cell(b.seam_jump));
    row("seam_contrast", cell(o.seam_contrast), cell(b.seam_contrast));
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  CLI::App app{"Stylisation measures between an output image and a reference, in an object mask and its silhouette band."};

  std::string a_path, b_path, mask_path, source_path, atlas_path;
  int band = ss::kDefaultBand;
  bool json = false;
  ss::metrics::CompareOptions o;
  app.add_option("A", a_path, "output image (RGB)")->required();
  app.add_option("B", b_path, "reference image (RGB), the same size")->required();
  app.add_option("--mask", mask_path, "object mask (non-zero = inside)")->required();
  app.add_option("--band", band, "silhouette band, px outside the object")->capture_default_str();
  app.add_option("--source", source_path, "A's source map (16-bit PNG as analogy_render --dump writes: R = x, G = y, B = 65535)");
  app.add_option("--atlas", atlas_path, "the style atlas JSON the source map points into (for atlas_share)");
  app.add_flag("--json", json, "print JSON instead of a table");
  app.add_option("--tone_sigma", o.tone.sigma, "tone blur sigma, px")->capture_default_str();
  app.add_option("--scales", o.texture.scales, "band-pass octaves")->capture_default_str();
  app.add_option("--orientation_bins", o.texture.orientation_bins, "gradient-orientation bins")->capture_default_str();
  app.add_option("--patch", o.patches.patch, "patch side for the sliced Wasserstein distance, px")->capture_default_str();
  app.add_option("--projections", o.patches.projections, "random directions")->capture_default_str();
  app.add_option("--max_patches", o.patches.max_patches, "patches sampled per region")->capture_default_str();
  app.add_option("--seed", o.patches.seed, "seed of the directions and the sample")->capture_default_str();
  app.add_option("--ssim_sigma", o.ssim.sigma, "SSIM window sigma, px")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }

  try {
    o.check();
    ss::check_arg(band >= 0 && band <= 256, "band", band, "0 to 256 px");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ss_imgdiff: %s\n", e.what());
    return 1;
  }

  try {
    const cv::Mat a = ss::load_rgb8(a_path), b = ss::load_rgb8(b_path);
    const cv::Mat mask = ss::load_gray8(mask_path);
    if (b.size() != a.size()) ss::fail_input("image", b_path, "is " + ss::to_display(b.size()) + ", A is " + ss::to_display(a.size()));
    if (mask.size() != a.size()) ss::fail_input("mask", mask_path, "is " + ss::to_display(mask.size()) + ", A is " + ss::to_display(a.size()));
    if (cv::countNonZero(mask) == 0) ss::fail_input("mask", mask_path, "has no object pixels");
    const ss::GBuffer gb = ss::metrics::gbuffer_from_mask(mask, band);
    ss::metrics::Scores scores;
    if (source_path.empty()) {
      if (!atlas_path.empty()) ss::fail_arg("--atlas", ss::to_display(atlas_path), "a --source map to go with it");
      scores = ss::metrics::compare(a, b, gb, o);
    } else {
      const cv::Mat source = ss::metrics::load_source_map(source_path);
      if (source.size() != a.size()) ss::fail_input("source map", source_path, "is " + ss::to_display(source.size()) + ", A is " + ss::to_display(a.size()));
      const cv::Mat domain = atlas_path.empty() ? cv::Mat() : ss::metrics::atlas_domain(ss::load_atlas(atlas_path));
      scores = ss::metrics::compare(a, b, gb, source, domain, o);
    }
    if (json) {
      std::cout << ss::metrics::to_json(scores).dump(2) << "\n";
    } else {
      print_table(scores);
    }
    return 0;
  } catch (const std::invalid_argument& e) {  // InputError included
    std::fprintf(stderr, "ss_imgdiff: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ss_imgdiff: %s\n", e.what());
    return 3;
  }
}
