// ss_studio's command line as a function: never prints or exits (main.cpp calls it, and so can a
// fuzz target).
#pragma once

#include <string>

#include "ss/core/exit_codes.hpp"
#include "studio_limits.hpp"

namespace ss::apps {

struct StudioArgs {
  std::string host = "127.0.0.1";  // loopback unless asked otherwise
  int port = 8080;                 // 0 = any free port (the printed URL names it)
  std::string data;                // the bundled styles and meshes; "" = ss::bundled_data_dir()
  std::string web;                 // the page's folder; "" = found beside the program or the data
  std::string work;                // the sessions' working folder; "" = a new temporary folder
  ss::studio::Limits limits;       // checked
};

// Refuses bad values (a port outside 0..65535, limits out of range), a --data or --web that is not
// a folder, and a --work that exists and is not an empty folder (the studio deletes what it writes
// there).
ss::ParsedArgs<StudioArgs> parse_studio_args(int argc, const char* const* argv);

}  // namespace ss::apps
