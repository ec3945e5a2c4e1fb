#include "cli.hpp"

#include <algorithm>

#include <CLI/CLI.hpp>

#include "ss/apps/command_line.hpp"

#include "ss/core/gbuffer.hpp"

namespace ss::apps {

ss::ParsedArgs<ImgDiffArgs> parse_imgdiff_args(int argc, const char* const* argv) {
  ImgDiffArgs a;
  a.band = ss::kDefaultBand;
  ss::metrics::CompareOptions& o = a.compare;
  CLI::App app{"Stylisation measures between an output image and a reference, in an object mask and its silhouette band."};
  app.footer(ss::kExitCodesHelp);
  app.add_option("A", a.a, "output image (RGB)")->required();
  app.add_option("B", a.b, "reference image (RGB), the same size")->required();
  app.add_option("--mask", a.mask, "object mask (non-zero = inside)")->required();
  app.add_option("--band", a.band, "silhouette band, px outside the object")->capture_default_str();
  app.add_option("--source", a.source, "A's source map (16-bit PNG as analogy_render --dump writes: R = x, G = y, B = 65535)");
  app.add_option("--atlas", a.atlas, "the style atlas JSON the source map points into (for atlas_share)");
  app.add_flag("--json", a.json, "print JSON instead of a table");
  app.add_option("--tone_sigma", o.tone.sigma, "tone blur sigma, px")->capture_default_str();
  app.add_option("--scales", o.texture.scales, "band-pass octaves")->capture_default_str();
  app.add_option("--orientation_bins", o.texture.orientation_bins, "gradient-orientation bins")->capture_default_str();
  app.add_option("--patch", o.patches.patch, "patch side for the sliced Wasserstein distance, px")->capture_default_str();
  app.add_option("--projections", o.patches.projections, "random directions")->capture_default_str();
  app.add_option("--max_patches", o.patches.max_patches, "patches sampled per region")->capture_default_str();
  // CLI11 would wrap a negative value into the unsigned seed: refuse it instead.
  app.add_option("--seed", o.patches.seed, "seed of the directions and the sample (0 or more)")
      ->check(CLI::Validator(
          [](std::string& v) { return !v.empty() && v.front() == '-' ? "expected 0 or more, not " + v : std::string(); },
          "0 or more"))
      ->capture_default_str();
  app.add_option("--ssim_sigma", o.ssim.sigma, "SSIM window sigma, px")->capture_default_str();
  return ss::apps::parse_command_line<ImgDiffArgs>(app, argc, argv, [&] {
    // CLI11 takes "" as given: refuse empty paths for the required arguments.
    if (a.a.empty() || a.b.empty()) throw ss::UsageError("A and B: expected two image paths, got an empty one");
    if (a.mask.empty()) throw ss::UsageError("--mask: an empty path");
    o.check();
    ss::check_arg(a.band >= 0 && a.band <= 256, "band", a.band, "0 to 256 px");
    if (!a.atlas.empty() && a.source.empty()) ss::fail_arg("--atlas", ss::to_display(a.atlas), "a --source map to go with it");
    return std::move(a);
  });
}

}  // namespace ss::apps
