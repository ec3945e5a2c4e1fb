// make_style: draw a procedural style on a sphere and save it as a style atlas (PNG + JSON), and
// optionally the same style drawn on an analytic target (its ground truth) with the target's
// G-buffer. Flags carry the names of ss::procedural::StyleOptions and TargetOptions fields, in
// kebab-case (--image-size and --target-shape are the atlas size and the target shape: README).
//
//   make_style --kind hatching --outline --seed 1 --out data/styles/pencil_hatching.json
//   make_style --kind stipple --out s.json --target-shape torus --rotation 60,0,20 --truth torus_truth.png
//   make_style --from data/styles/pencil_hatching.json --target-shape blob --truth blob_truth.png
//   make_style --from data/styles/pencil_hatching.json --seed 2 --target-shape blob --truth blob_floor.png
//
// Exit codes (ss/core/exit_codes.hpp): 0 ok, 1 other failure (an output that could not be written),
// 2 bad or contradicting flags (outputs included, before any work), 3 bad input file (--from),
// 5 interrupted.
// The command line is parsed by cli.cpp.
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli.hpp"
#include "ss/core/atlas.hpp"
#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"
#include "ss/core/exit_codes.hpp"
#include "ss/core/file_io.hpp"
#include "ss/core/gbuffer.hpp"
#include "ss/core/image_io.hpp"
#include "ss/procedural/procedural.hpp"

namespace {

void on_signal(int) {
  ss::remove_pending_temporaries_from_signal_handler();
  std::_Exit(ss::exit_code::interrupted);
}

int run(int argc, char** argv) {
  namespace sp = ss::procedural;
  const auto parsed = ss::apps::parse_make_style_args(argc, argv);
  if (!parsed.options) return ss::finish_parse("make_style", parsed);
  const ss::apps::MakeStyleArgs& a = *parsed.options;
  sp::StyleOptions o = a.style;
  if (!a.from.empty()) {
    const nlohmann::json j = ss::load_atlas_json(a.from);
    if (!j.contains("procedural")) ss::fail_input("atlas", a.from, "has no \"procedural\" field (not written by make_style)");
    try {
      o = sp::style_options_from_json(j["procedural"]);
    } catch (const std::invalid_argument& e) {
      ss::fail_input("atlas", a.from, e.what());
    }
    a.apply_flags(o);
    o.check();  // a flag may not fit with the stored options: a usage error
  }
  ss::throw_if_cancelled();
  if (!a.out.empty()) {
    const ss::StyleAtlas atlas = sp::make_atlas(o, a.size, a.margin);
    nlohmann::json extra;
    extra["procedural"] = sp::to_json(o);
    extra["generator"] = "make_style (modules/procedural)";
    ss::save_atlas(a.out, atlas, extra);
  }
  if (!a.truth.empty() || !a.target_normals.empty() || !a.target_mask.empty()) {
    const ss::GBuffer gb = sp::analytic_target(a.target);
    if (!a.truth.empty()) ss::write_image(a.truth, sp::draw(gb, o));
    if (!a.target_normals.empty()) ss::write_image(a.target_normals, ss::encode_normals(gb, CV_16U));
    if (!a.target_mask.empty()) ss::write_image(a.target_mask, gb.mask);
  }
  return ss::exit_code::ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return ss::run_app("make_style", [&] { return run(argc, argv); });
}
