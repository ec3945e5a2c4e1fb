// Batches: one call renders several meshes and views with the style loaded once. The output flags
// (--out, --stats, --dump) are patterns whose placeholders each render fills in:
//   {mesh}       the mesh file's stem ("bunny" for data/meshes/bunny.obj)
//   {azimuth}    the view's azimuth in degrees, in its shortest form (0, 22.5, -30)
//   {elevation}  the view's elevation, the same way
//   {index}      the render's place in the batch, from 0 (meshes in the order given, then
//                elevations, then azimuths)
// A pattern that would write two outputs to one name is refused before any work.
#pragma once

#include <string>
#include <string_view>

#include "cli.hpp"

namespace ss::apps {

// Shortest text that reads back as `degrees` ("0", "22.5", "-30").
std::string format_angle(double degrees);

// `pattern` with the placeholders filled in for `job`; refuses (ss::UsageError naming `flag`) an
// unknown placeholder, an unclosed brace, and {mesh}, {azimuth} or {elevation} without --mesh.
std::string expand_placeholders(std::string_view flag, const std::string& pattern, const Job& job);

// Fills a.jobs from a.meshes (or the normal map), a.elevations and a.azimuths, and checks every
// file they would write: each folder exists, the extensions fit, no two names are one file and
// none is an input. Throws ss::UsageError naming the flag.
void plan_jobs(AnalogyRenderArgs& a);

}  // namespace ss::apps
