// make_style's command line as a function: never prints or exits (make_style.cpp and the fuzz
// target fuzz/targets/app_args_fuzz.cpp call it).
#pragma once

#include <functional>
#include <string>

#include "ss/core/exit_codes.hpp"
#include "ss/procedural/procedural.hpp"

namespace ss::apps {

struct MakeStyleArgs {
  std::string out, from, truth, target_normals, target_mask;
  int size = 256, margin = 16;  // checked (16..8192, 0..256 leaving a disc of radius >= 3)
  // Without --from: the kind's defaults with the flags applied, checked.
  ss::procedural::StyleOptions style;
  // The style flags given; with --from they override the options stored in that atlas (then
  // check() the result: a stored option may not fit with a flag).
  std::function<void(ss::procedural::StyleOptions&)> apply_flags;
  ss::procedural::TargetOptions target;  // checked
};

ss::ParsedArgs<MakeStyleArgs> parse_make_style_args(int argc, const char* const* argv);

}  // namespace ss::apps
