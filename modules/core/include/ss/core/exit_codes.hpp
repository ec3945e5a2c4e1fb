// The exit codes every stylespheres app uses, and the main() wrapper that maps exceptions onto them.
//
//   code  meaning
//   0     ok (also --help)
//   1     other failure (an output that could not be written, an internal error)
//   2     usage: an unknown flag, a missing or bad value, flags that contradict each other,
//         a value out of range (ss::UsageError, std::invalid_argument from ss::check_arg)
//   3     bad input file: unreadable, truncated, corrupt, too large, wrong kind (ss::InputError)
//   4     nothing found: the input is readable but holds nothing to work on (no sphere in a scan)
//   5     interrupted by SIGINT or SIGTERM; no output and no temporary is left behind
//
// A failure prints exactly one line on stderr, "<app>: <message>", and writes no output file.
#pragma once

#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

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

// The text each app's --help ends with.
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 other failure, 2 bad or contradicting flags, 3 bad input file, "
    "4 nothing found (no sphere), 5 interrupted (SIGINT/SIGTERM; nothing written).";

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
