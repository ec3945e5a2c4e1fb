// Fuzzes sphere_calibrate's argument parsing (apps/sphere_calibrate/cli.hpp).
#include "app_args.hpp"
#include "cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ss_fuzz::Argv a = ss_fuzz::split_args("sphere_calibrate", data, size);
  const auto p = ss::apps::parse_sphere_calibrate_args(a.argc(), a.argv());
  ss_fuzz::check_contract(p);
  if (p.options) {
    p.options->calib.check();
    if (p.options->scan.empty()) ss_fuzz::violated("no scan", p.options->out);
  }
  return 0;
}
