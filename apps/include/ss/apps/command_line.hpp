// The one way every app turns its CLI11 command line into ss::ParsedArgs (ss/core/exit_codes.hpp):
// --help gives the help text (code 0); a CLI11 parse error, or a std::invalid_argument thrown while
// the parsed values are checked (ss::check_arg, ss::UsageError), gives one line (code 2); otherwise
// the options that `finish` returns. Never prints, never exits (the fuzz targets call it).
#pragma once
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>

#include "ss/core/exit_codes.hpp"

namespace ss::apps {

// CLI11's messages may span lines; an app's error is one line on stderr.
inline std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// `finish()` checks and converts what app.parse() filled in and returns the Options.
template <class Options, class Finish>
ParsedArgs<Options> parse_command_line(CLI::App& app, int argc, const char* const* argv, Finish&& finish) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return ParsedArgs<Options>::help(app.help());
  } catch (const CLI::CallForAllHelp&) {
    return ParsedArgs<Options>::help(app.help());
  } catch (const CLI::ParseError& e) {
    return ParsedArgs<Options>::error(one_line(e.what()));
  }
  try {
    return ParsedArgs<Options>::run(std::forward<Finish>(finish)());
  } catch (const std::invalid_argument& e) {
    return ParsedArgs<Options>::error(one_line(e.what()));
  }
}

}  // namespace ss::apps
