// ss_imgdiff: the stylisation measures of ss::metrics between an output and a reference, inside
// an object mask and in its silhouette band, as a table or JSON.
//
//   ss_imgdiff out.png truth.png --mask mask.png
//   ss_imgdiff out.png truth.png --mask mask.png --band 10 --source out_source.png --atlas style.json --json
//
// Flags carry the names of ss::metrics::CompareOptions fields (tone_sigma = tone.sigma, ...).
// Exit codes (ss/core/exit_codes.hpp, shared by all apps): 0 ok, 1 other failure, 2 bad or
// contradicting flags, 3 bad input file, 5 interrupted. The command line is parsed by cli.cpp.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/check.hpp"
#include "ss/core/exit_codes.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/image_io.hpp"
#include "ss/metrics/metrics.hpp"

namespace {

void on_signal(int) { std::_Exit(ss::exit_code::interrupted); }  // writes no file: nothing to remove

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
  row("darkening", cell(s.object.darkening), cell(s.band.darkening));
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

int run(int argc, char** argv) {
  const auto parsed = ss::apps::parse_imgdiff_args(argc, argv);
  if (!parsed.options) return ss::finish_parse("ss_imgdiff", parsed);
  const ss::apps::ImgDiffArgs& args = *parsed.options;
  const std::string &a_path = args.a, &b_path = args.b, &mask_path = args.mask, &source_path = args.source,
                    &atlas_path = args.atlas;
  const ss::metrics::CompareOptions& o = args.compare;
  const cv::Mat a = ss::load_rgb8(a_path), b = ss::load_rgb8(b_path);
  const cv::Mat mask = ss::load_gray8(mask_path);
  if (b.size() != a.size()) ss::fail_input("image", b_path, "is " + ss::to_display(b.size()) + ", A is " + ss::to_display(a.size()));
  if (mask.size() != a.size()) ss::fail_input("mask", mask_path, "is " + ss::to_display(mask.size()) + ", A is " + ss::to_display(a.size()));
  if (cv::countNonZero(mask) == 0) ss::fail_input("mask", mask_path, "has no object pixels");
  const ss::GBuffer gb = ss::metrics::gbuffer_from_mask(mask, args.band);
  ss::metrics::Scores scores;
  if (source_path.empty()) {
    scores = ss::metrics::compare(a, b, gb, o);
  } else {
    const cv::Mat source = ss::metrics::load_source_map(source_path);
    if (source.size() != a.size()) ss::fail_input("source map", source_path, "is " + ss::to_display(source.size()) + ", A is " + ss::to_display(a.size()));
    const cv::Mat domain = atlas_path.empty() ? cv::Mat() : ss::metrics::atlas_domain(ss::load_atlas(atlas_path));
    scores = ss::metrics::compare(a, b, gb, source, domain, o);
  }
  if (args.json) {
    std::cout << ss::metrics::to_json(scores).dump(2) << "\n";
  } else {
    print_table(scores);
  }
  return ss::exit_code::ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return ss::run_app("ss_imgdiff", [&] { return run(argc, argv); });
}
