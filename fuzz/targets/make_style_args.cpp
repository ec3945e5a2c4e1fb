// Fuzzes make_style's argument parsing (apps/make_style/cli.hpp), including the flags' overrides of
// an atlas's stored options (apply_flags on the defaults of every kind must not crash).
#include "app_args.hpp"
#include "cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sp = ss::procedural;
  const ss_fuzz::Argv a = ss_fuzz::split_args("make_style", data, size);
  const auto p = ss::apps::parse_make_style_args(a.argc(), a.argv());
  ss_fuzz::check_contract(p);
  if (p.options) {
    const auto& o = *p.options;
    if (o.from.empty()) o.style.check();
    if (!o.apply_flags) ss_fuzz::violated("no apply_flags", o.out);
    sp::StyleOptions s = sp::default_options(sp::StyleKind::Stipple);  // as if --from named a stipple atlas
    o.apply_flags(s);
    try {
      s.check();
    } catch (const std::invalid_argument&) {  // a flag that does not fit the stored options: refused later
    }
  }
  return 0;
}
