// analogy_render's command line as a function: parse_analogy_render_args never prints or exits, so
// that main() stays thin and fuzz/targets/analogy_render_args_fuzz.cpp can feed it anything.
// Build-dependent flags (--mesh camera, full-* analogies) follow the SS_HAVE_* definitions, which
// the analogy_render_cli target exports to whoever links it.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "ss/core/exit_codes.hpp"
#include "ss/synth/options.hpp"

#if SS_HAVE_RENDER && SS_HAVE_MESH
#include "ss/render/renderer.hpp"
#endif
#if SS_HAVE_ANALOGY
#include "ss/analogy/analogy.hpp"
#endif

namespace ss::apps {

// --background: "paper" (the atlas's), "transparent", "R,G,B" (0..255) or "#rrggbb".
struct Background {
  enum Kind { Paper, Transparent, Colour } kind = Paper;
  cv::Vec3b colour;
};
Background parse_background(const std::string& s);  // throws ss::UsageError

struct AnalogyRenderArgs {
  std::string style, mesh, normals, mask, out, dump, stats;
  std::string background_text = "paper";  // as given, for --stats
  Background background;
  bool has_disc = false;  // --disc cx,cy,r given (only for plain-image styles)
  double disc_cx = 0, disc_cy = 0, disc_r = 0;
  bool style_is_atlas = false;  // STYLE ends in .json
  ss::synth::Options synth;     // checked; --preset's settings under the explicit flags
  std::string preset = "coherent";  // --preset as given (the default mode when absent)
  std::string search_text = "coherent";
  bool full = false;  // --search full-flann | full-exact
  bool allow_atlas_outside = false;  // an atlas JSON may name an image outside its own folder
#if SS_HAVE_RENDER && SS_HAVE_MESH
  ss::render::CameraOptions camera;  // checked
  double azimuth_step = 0, elevation_step = 0;  // --dump's motion to the neighbouring frames; checked
#endif
#if SS_HAVE_ANALOGY
  ss::analogy::Options analogy;  // checked
  bool quiet = false;
#endif
};

// argv[0] is the program name. Refuses unknown flags, bad values, out-of-range values and
// contradictions (--mesh with --normals, --disc with an atlas, an output extension it cannot write,
// a full-* search or --mesh in a build without them) with a one-line message and exit_code::usage.
ss::ParsedArgs<AnalogyRenderArgs> parse_analogy_render_args(int argc, const char* const* argv);

}  // namespace ss::apps
