// Fuzzes analogy_render's argument parsing (apps/analogy_render/cli.hpp): any command line gives
// checked options, help or one line of usage error; never a crash, an escaped exception or a hang.
#include "app_args.hpp"
#include "cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ss_fuzz::Argv a = ss_fuzz::split_args("analogy_render", data, size);
  const auto p = ss::apps::parse_analogy_render_args(a.argc(), a.argv());
  ss_fuzz::check_contract(p);
  if (p.options) {
    p.options->synth.check();  // what the parser let through is valid (throws = a finding)
    if (p.options->out.empty() || p.options->style.empty()) ss_fuzz::violated("required flag missing", p.options->out);
    if (!p.options->meshes.empty() && !p.options->normals.empty()) ss_fuzz::violated("--mesh with --normals", p.options->normals);
    if (p.options->jobs.empty()) ss_fuzz::violated("no render planned", p.options->out);
    if (p.options->has_disc && !(p.options->disc_r > 0)) ss_fuzz::violated("disc radius <= 0", p.options->style);
  }
  return 0;
}
