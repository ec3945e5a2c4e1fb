// ss_imgdiff's command line as a function: never prints or exits (ss_imgdiff.cpp and the fuzz
// target fuzz/targets/app_args_fuzz.cpp call it).
#pragma once

#include <string>

#include "ss/core/exit_codes.hpp"
#include "ss/metrics/metrics.hpp"

namespace ss::apps {

struct ImgDiffArgs {
  std::string a, b, mask, source, atlas;
  int band = 0;  // checked, 0..256
  bool json = false;
  ss::metrics::CompareOptions compare;  // checked
};

// Refuses --atlas without --source (the atlas only serves the source map) as well as bad values.
ss::ParsedArgs<ImgDiffArgs> parse_imgdiff_args(int argc, const char* const* argv);

}  // namespace ss::apps
