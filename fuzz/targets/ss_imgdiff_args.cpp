// Fuzzes ss_imgdiff's argument parsing (apps/ss_imgdiff/cli.hpp).
#include "app_args.hpp"
#include "cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ss_fuzz::Argv a = ss_fuzz::split_args("ss_imgdiff", data, size);
  const auto p = ss::apps::parse_imgdiff_args(a.argc(), a.argv());
  ss_fuzz::check_contract(p);
  if (p.options) {
    if (p.options->a.empty() || p.options->b.empty() || p.options->mask.empty()) ss_fuzz::violated("empty required path", p.options->a);
    p.options->compare.check();
    if (!p.options->atlas.empty() && p.options->source.empty()) ss_fuzz::violated("--atlas without --source", p.options->atlas);
  }
  return 0;
}
