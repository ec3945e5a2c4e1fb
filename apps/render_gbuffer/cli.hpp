// render_gbuffer's command line as a function: never prints or exits (main.cpp and the fuzz
// target fuzz/targets/app_args_fuzz.cpp call it).
#pragma once

#include <string>

#include "ss/core/exit_codes.hpp"
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"

namespace ss::apps {

struct RenderGbufferArgs {
  std::string mesh, out, mask_out, depth, report;  // --mesh, --out, --mask-out, --depth, --report
  std::string motion_next, motion_prev;  // EXR: motion to the neighbouring frames (--azimuth-step)
  double azimuth_step = 0, elevation_step = 0;  // degrees a frame to the neighbouring frames; checked
  int band = 0;                      // checked, 0..256
  ss::mesh::LoadOptions load;        // checked
  ss::render::CameraOptions camera;  // checked
};

ss::ParsedArgs<RenderGbufferArgs> parse_render_gbuffer_args(int argc, const char* const* argv);

}  // namespace ss::apps
