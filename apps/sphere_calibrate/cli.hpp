// sphere_calibrate's command line as a function: never prints or exits (main.cpp and the fuzz
// target fuzz/targets/app_args_fuzz.cpp call it).
#pragma once

#include <string>

#include "ss/calib/calib.hpp"
#include "ss/core/exit_codes.hpp"

namespace ss::apps {

struct SphereCalibrateArgs {
  std::string scan, out = "atlas.json", overlay;
  ss::calib::CalibOptions calib;  // checked
};

// "cx,cy,r" in scan pixels; throws std::invalid_argument otherwise.
ss::calib::Hint parse_hint(const std::string& s);

ss::ParsedArgs<SphereCalibrateArgs> parse_sphere_calibrate_args(int argc, const char* const* argv);

}  // namespace ss::apps
