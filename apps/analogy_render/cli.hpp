// analogy_render's command line as a function: parse_analogy_render_args never prints or exits, so
// that main() stays thin and fuzz/targets/analogy_render_args.cpp can feed it anything.
// Build-dependent flags (--mesh and the camera, full-* analogies) follow the SS_HAVE_* definitions,
// which the analogy_render_cli target exports to whoever links it.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ss/core/exit_codes.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/options.hpp"

#if SS_HAVE_RENDER && SS_HAVE_MESH
#include "ss/mesh/mesh.hpp"
#include "ss/render/camera.hpp"
#endif
#if SS_HAVE_ANALOGY
#include "ss/analogy/options.hpp"
#endif
#if SS_HAVE_SEQUENCE
#include "ss/video/video.hpp"
#endif

namespace ss::apps {

// A sequence (--frames, --camera-path, --mesh-sequence): one call renders every frame, the style
// loaded once, one renderer for all (sequence_run.hpp). `out` is then a printf pattern.
struct SequenceArgs {
  bool on = false;          // one of the three flags given
  int frames = 0;           // --frames; 0 when not given (a camera path's or mesh sequence's own count)
  double orbit = 0;         // --orbit DEG: frame i at azimuth + i * DEG / frames
  std::string camera_path;  // --camera-path FILE.json
  std::string mesh_sequence;  // --mesh-sequence PATTERN
  std::string video;        // --video FILE.mp4, "" when not asked for
#if SS_HAVE_SEQUENCE
  ss::video::VideoOptions video_options;  // --fps
#endif
};

// One render of a batch: a mesh (or the normal map) seen from one view, and the files it writes
// (the output patterns with the placeholders filled in; stats and dump "" when not asked for).
struct Job {
  std::size_t index = 0;
  std::string mesh;  // "" for --normals
  double azimuth = 0, elevation = 0;
  std::string out, stats, dump;
};

struct AnalogyRenderArgs {
  std::string style, normals, mask, manifest;
  std::vector<std::string> meshes;  // --mesh, repeatable
  std::string out, dump, stats;     // as given: patterns with {mesh} {azimuth} {elevation} {index}
  ss::synth::OutputOptions output;    // checked: --background and --bit-depth (ss::synth::output_fields())
  ss::synth::Background background;   // of `output`, with the synthesis's seed
  bool has_disc = false;  // --disc cx,cy,r given (only for plain-image styles)
  double disc_cx = 0, disc_cy = 0, disc_r = 0;
  bool style_is_atlas = false;  // STYLE ends in .json
  ss::synth::Options synth;     // checked; --preset's settings under the explicit flags
  std::string preset = "coherent";  // --preset as given (the default mode when absent)
  bool full = false;  // --search full-flann | full-exact
  bool allow_atlas_outside = false;  // an atlas JSON may name an image outside its own folder
  bool quiet = false;
  std::vector<double> azimuths{0.0}, elevations{0.0};  // --azimuth, --elevation: one or several views
#if SS_HAVE_RENDER && SS_HAVE_MESH
  ss::render::CameraOptions camera;  // checked; azimuth and elevation are each job's
  std::string camera_matrix;         // --camera-matrix: the whole camera from a file, instead of the camera flags
  ss::mesh::LoadOptions load;        // checked
  double azimuth_step = 0, elevation_step = 0;  // --dump's motion to the neighbouring frames; checked
#endif
#if SS_HAVE_ANALOGY
  ss::analogy::Options analogy;  // checked
#endif
  SequenceArgs sequence;
  // Meshes x elevations x azimuths (mesh-major, azimuth fastest), or the one normal-map job. Every
  // file they name is distinct, none is an input, and every folder exists. Empty for a sequence.
  std::vector<Job> jobs;
};

// argv[0] is the program name. Refuses unknown flags, bad values, out-of-range values and
// contradictions (--mesh with --normals, --disc with an atlas, an output extension it cannot write,
// two outputs with one name, a full-* search or --mesh in a build without them) with a one-line
// message and exit_code::usage.
ss::ParsedArgs<AnalogyRenderArgs> parse_analogy_render_args(int argc, const char* const* argv);

}  // namespace ss::apps
