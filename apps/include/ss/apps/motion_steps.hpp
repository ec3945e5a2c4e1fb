// The flags that give a still its neighbouring frames, for the motion fields: the next frame's
// camera is --azimuth-step and --elevation-step degrees on, the previous frame's as far back
// (ss::render::motion_to_neighbours). render_gbuffer and analogy_render declare them here so that
// they mean the same in both.
#pragma once

#include <cmath>
#include <string>

#include "ss/apps/command_line.hpp"
#include "ss/core/exit_codes.hpp"

namespace ss::apps {

// `azimuth_step` and `elevation_step` are the app's fields (degrees a frame, 0 = none).
inline void add_motion_step_flags(CommandLine& cli, double& azimuth_step, double& elevation_step) {
  cli.number("--azimuth-step", azimuth_step,
             "motion: the next frame's azimuth is this many degrees on, the previous frame's as many back", {},
             "a finite angle in degrees");
  cli.number("--elevation-step", elevation_step, "motion: the same for the elevation, degrees", {},
             "a finite angle in degrees");
}

inline bool has_motion_steps(double azimuth_step, double elevation_step) {
  return azimuth_step != 0 || elevation_step != 0;
}

// Refuses steps that take a neighbour's elevation out of -90 to 90.
inline void check_motion_steps(double elevation_step, double elevation) {
  if (std::abs(elevation) + std::abs(elevation_step) > 90) {
    throw UsageError("--elevation-step " + to_display(elevation_step) + ": the neighbouring frames' elevation (" +
                     to_display(elevation) + " +- the step) must stay within -90 to 90");
  }
}

}  // namespace ss::apps
