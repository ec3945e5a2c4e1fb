#include "cli.hpp"

#include "ss/apps/command_line.hpp"
#include "ss/core/gbuffer.hpp"

namespace ss::apps {

namespace {

AppInfo app_info() {
  AppInfo info;
  info.name = "ss_imgdiff";
  info.summary = "Stylisation measures between an output image and a reference, in an object mask and its silhouette band.";
  info.usage = "ss_imgdiff A B --mask MASK [--source SOURCE.png [--atlas ATLAS.json]] [--json] [flags]";
  info.exit_codes = {ss::exit_code::ok, ss::exit_code::failure, ss::exit_code::usage, ss::exit_code::bad_input,
                     ss::exit_code::interrupted};
  info.examples = {"ss_imgdiff out.png truth.png --mask mask.png",
                   "ss_imgdiff out.png truth.png --mask mask.png --source dump/source.png --atlas style.json --json"};
  return info;
}

}  // namespace

ss::ParsedArgs<ImgDiffArgs> parse_imgdiff_args(int argc, const char* const* argv) {
  ImgDiffArgs a;
  a.band = ss::kDefaultBand;
  ss::metrics::CompareOptions& o = a.compare;
  CommandLine cli(app_info());
  cli.group("Input");
  cli.positional("A", a.a, "output image (RGB)");
  cli.positional("B", a.b, "reference image (RGB), the same size");
  cli.input("--mask", a.mask, "MASK", "object mask (non-zero = inside)", true);
  cli.input("--source", a.source, "SOURCE.png", "A's source map (16-bit PNG as analogy_render --dump writes)");
  cli.input("--atlas", a.atlas, "ATLAS.json", "the style atlas the source map points into (for atlas_share)");
  cli.group("Measures");
  cli.number("--band", a.band, "silhouette band, px outside the object", {.min = 0, .max = 256}, "0 to 256 px");
  cli.number("--tone-sigma", o.tone.sigma, "tone blur sigma, px");
  cli.number("--scales", o.texture.scales, "band-pass octaves");
  cli.number("--orientation-bins", o.texture.orientation_bins, "gradient-orientation bins");
  cli.number("--patch", o.patches.patch, "patch side for the sliced Wasserstein distance, px");
  cli.number("--projections", o.patches.projections, "random directions");
  cli.number("--max-patches", o.patches.max_patches, "patches sampled per region");
  cli.number("--seed", o.patches.seed, "seed of the directions and the sample");
  cli.number("--ssim-sigma", o.ssim.sigma, "SSIM window sigma, px");
  cli.group("Output");
  cli.flag("--json", a.json, "print JSON instead of a table");
  return cli.parse<ImgDiffArgs>(argc, argv, [&] {
    o.check();
    if (!a.atlas.empty() && a.source.empty()) ss::fail_arg("--atlas", ss::to_display(a.atlas), "a --source map to go with it");
    return std::move(a);
  });
}

}  // namespace ss::apps
