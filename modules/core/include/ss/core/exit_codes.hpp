// The exit codes of every stylespheres app, and the main() wrapper that maps exceptions onto them.
// The table is kExitCodes below (apps/README.md shows it); each app's --help lists only the codes
// that app can return.
//
// A failure prints exactly one line on stderr, "<app>: <message>", and writes no output file.
#pragma once

#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ss/core/cancel.hpp"
#include "ss/core/check.hpp"

namespace ss {

namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int failure = 1;
inline constexpr int usage = 2;
inline constexpr int bad_input = 3;
inline constexpr int nothing_found = 4;
inline constexpr int interrupted = 5;
}  // namespace exit_code

// The table: each code, a few words for --help, and what it means in full.
struct ExitCodeInfo {
  int code;
  const char* brief;
  const char* meaning;
};
inline constexpr ExitCodeInfo kExitCodes[] = {
    {exit_code::ok, "ok", "ok (also --help and --version)"},
    {exit_code::failure, "other failure",
     "other failure: an output that could not be written (disk full, no permission), an internal error"},
    {exit_code::usage, "bad or contradicting flags",
     "usage: an unknown flag, a missing or bad value, flags that contradict each other, a value out of range, "
     "an output that cannot be written where it is named (its folder missing, a wrong extension, two flags "
     "naming one file); refused before any work"},
    {exit_code::bad_input, "bad input file",
     "bad input file: unreadable, empty, truncated, corrupt, too large, of the wrong kind"},
    {exit_code::nothing_found, "nothing found (no sphere)",
     "nothing found: the input is readable but holds nothing to work on (no sphere in a drawing, or an "
     "ambiguous one)"},
    {exit_code::interrupted, "interrupted (SIGINT/SIGTERM; nothing half-written)",
     "interrupted by SIGINT or SIGTERM: no partial output and no temporary is left behind"},
};

// "Exit codes: 0 ok, 2 bad or contradicting flags, ..." for the codes an app can return.
inline std::string exit_codes_help(const std::vector<int>& codes) {
  std::string s = "Exit codes:";
  for (const ExitCodeInfo& e : kExitCodes) {
    for (const int c : codes) {
      if (c == e.code) s.append(s.back() == ':' ? " " : ", ").append(std::to_string(e.code)).append(" ").append(e.brief);
    }
  }
  return s + ".";
}

// A bad command line: unknown flag, bad value, contradiction, out of range. Exit code 2.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The input was read but holds nothing to work on (e.g. no sphere in a scan). Exit code 4.
class NothingFoundError : public InputError {
 public:
  using InputError::InputError;
};

// What an app's parse_<app>_args returns: the options to run with, or the help text (code 0) or a
// one-line usage error (code 2). Parsing never prints and never exits.
template <class Options>
struct ParsedArgs {
  std::optional<Options> options;  // set: run with these
  int exit_code = exit_code::ok;   // when !options: exit_code::ok (help) or exit_code::usage
  std::string text;                // when !options: the help text, or the error message

  static ParsedArgs run(Options o) {
    ParsedArgs p;
    p.options = std::move(o);
    return p;
  }
  static ParsedArgs help(std::string text) {
    ParsedArgs p;
    p.text = std::move(text);
    return p;
  }
  static ParsedArgs error(std::string message) {
    ParsedArgs p;
    p.exit_code = exit_code::usage;
    p.text = std::move(message);
    return p;
  }
};

// Maps an exception to its exit code (see the table above).
inline int exit_code_for(const std::exception& e) {
  if (dynamic_cast<const Cancelled*>(&e)) return exit_code::interrupted;
  if (cancelled()) return exit_code::interrupted;  // e.g. a write whose temporary a signal removed
  if (dynamic_cast<const NothingFoundError*>(&e)) return exit_code::nothing_found;
  if (dynamic_cast<const InputError*>(&e)) return exit_code::bad_input;
  if (dynamic_cast<const std::invalid_argument*>(&e)) return exit_code::usage;  // UsageError, check_arg
  return exit_code::failure;
}

// Runs fn() (returning an exit code) and turns what it throws into one stderr line and the table's
// code: `int main(int argc, char** argv) { return ss::run_app("my_app", [&] { return run(argc, argv); }); }`
template <class Fn>
int run_app(const char* name, Fn&& fn) noexcept {
  try {
    return std::forward<Fn>(fn)();
  } catch (const std::exception& e) {
    const int code = exit_code_for(e);
    if (code == exit_code::interrupted) {
      std::fprintf(stderr, "%s: interrupted\n", name);
    } else {
      std::fprintf(stderr, "%s: %s\n", name, e.what());
    }
    return code;
  } catch (...) {
    std::fprintf(stderr, "%s: unknown failure\n", name);
    return exit_code::failure;
  }
}

// Prints a ParsedArgs' help (stdout) or error (stderr, "<app>: <message>") and returns its code.
template <class Options>
int finish_parse(const char* name, const ParsedArgs<Options>& p) {
  if (p.exit_code == exit_code::ok) {
    std::fputs(p.text.c_str(), stdout);
  } else {
    std::fprintf(stderr, "%s: %s\n", name, p.text.c_str());
  }
  return p.exit_code;
}

}  // namespace ss
