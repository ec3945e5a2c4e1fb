// Fuzzes render_gbuffer's argument parsing (apps/render_gbuffer/cli.hpp).
#include "app_args.hpp"
#include "cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ss_fuzz::Argv a = ss_fuzz::split_args("render_gbuffer", data, size);
  const auto p = ss::apps::parse_render_gbuffer_args(a.argc(), a.argv());
  ss_fuzz::check_contract(p);
  if (p.options) {
    if (p.options->mesh.empty() || p.options->out.empty()) ss_fuzz::violated("empty required path", p.options->out);
    p.options->camera.check();
    p.options->load.check();
    if (p.options->band < 0 || p.options->band > 256) ss_fuzz::violated("band out of range", p.options->out);
  }
  return 0;
}
