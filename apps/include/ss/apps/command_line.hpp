// The one command-line grammar of the stylespheres apps, over CLI11's tokenizer.
//
//   - Flags are kebab-case; the snake_case spelling (an Options field's name) is taken too:
//     --tone_weight is --tone-weight, --weld_tolerance is --weld-tolerance.
//   - An options struct's registry (ss/core/fields.hpp) becomes one flag per field: numbers, names
//     and booleans (--ortho alone is on; --ortho on|off|true|false sets it either way), converted
//     with a message naming the flag and the type or range expected.
//   - --help (grouped, with examples and only the exit codes the app can return), --version and
//     --help-markdown (the option tables of the app's README) on every app.
//   - An unknown flag names the nearest real one ("did you mean --width?") and points to --help.
//   - Outputs are checked before any work: the folder exists, the extension fits, no two outputs
//     (or an output and an input) name one file.
//
// CommandLine never prints or exits: parse() returns ss::ParsedArgs (the options, or the text to
// print with code 0, or one line of usage error with code 2), so the fuzz targets can call it.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ss/core/exit_codes.hpp"
#include "ss/core/fields.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace ss::apps {

// The app's name, what it does, its usage line, the exit codes it can return and two examples.
struct AppInfo {
  std::string name;
  std::string summary;
  std::string usage;
  std::vector<int> exit_codes;
  std::vector<std::string> examples;
};

// One flag as --help and --help-markdown show it.
struct FlagDoc {
  std::string group = {};
  std::string flag = {};          // "--window", or a positional's name
  std::string value = {};         // "INT", "PATH", "on|off", "coherent|targeted|..."
  std::string range = {};         // the registry's words ("an odd number from 1 to 31"), or ""
  std::string default_text = {};  // "" when none
  std::string help = {};
  bool required = false;
};

// The one-line message for an unknown flag as typed (with its dashes), against the known names
// (without): "unknown flag --widht: did you mean --width? (see --help)".
std::string unknown_flag_message(std::string_view typed, const std::vector<std::string>& known);

// CLI11's messages may span lines; an app's error is one line on stderr.
std::string one_line(std::string s);

// The program version (the CMake project version).
std::string_view version();

class CommandLine {
 public:
  explicit CommandLine(AppInfo info);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  // The help section of the flags added next.
  void group(std::string title);

  // A file read (one), files read (the flag repeated), a file or folder written (checked before
  // any work unless `pattern`: the app expands and checks it), a positional argument, a switch,
  // and text the caller converts itself (its `value` names it in the help).
  void input(std::string_view flag, std::string& target, std::string value, std::string help, bool required = false);
  void inputs(std::string_view flag, std::vector<std::string>& target, std::string value, std::string help);
  void output(std::string_view flag, std::string& target, std::string value, std::string help,
              std::vector<std::string> extensions = {}, bool required = false, bool pattern = false);
  void positional(std::string_view name, std::string& target, std::string help);
  void flag(std::string_view flag, bool& target, std::string help);
  void text(std::string_view flag, std::string& target, std::string value, std::string help,
            std::string default_text = "");

  // A number, converted and range-checked like a registry field (kind from T: int, std::uint64_t,
  // double); `expected` words the range.
  template <class T>
  void number(std::string_view flag, T& target, std::string help, ss::fields::Range range = {},
              std::string expected = "");
  // Exactly `n` comma-separated numbers.
  void numbers(std::string_view flag, std::vector<double>& target, std::size_t n, std::string value, std::string help);

  // One flag per field of `registry` (those of `group` when not empty), applied to `target` after
  // the steps added before it. `lists`: fields that take comma-separated values (the target gets
  // the first; list() gives them all).
  template <class S>
  void fields(std::span<const ss::fields::Field<S>> registry, S& target, std::string_view group = "",
              std::vector<std::string_view> lists = {});

  // A step run after parsing, in order with the fields' steps (e.g. a preset applied before them).
  void step(std::function<void()> fn);

  // A flag that was renamed: refused with `message` (which names the new flag).
  void retired(std::string_view flag, std::string message);

  // Whether the flag was given; the values of a list field (after parse()).
  bool given(std::string_view flag) const;
  const std::vector<ss::fields::Value>& list(std::string_view flag) const;

  // Parses, runs the steps, checks the declared outputs, then `finish()`, which returns the options
  // (or throws std::invalid_argument: a usage error).
  template <class Args, class Finish>
  ss::ParsedArgs<Args> parse(int argc, const char* const* argv, Finish&& finish);

  std::string help() const;
  std::string markdown() const;
  std::vector<FlagDoc> docs() const;

 private:
  struct Bound;  // an option and how its text reaches its target
  // What parse() returns before `finish`: nullopt to go on, else the text and code to return.
  std::optional<std::pair<int, std::string>> parse_tokens(int argc, const char* const* argv);
  void apply();  // the steps and the output checks; throws std::invalid_argument
  Bound& add(std::string_view flag, FlagDoc doc);
  // A typed flag: `choices` are the names of a choice, the words of a bool or the forms of a text
  // (static storage); `accepts` a text's test (nullptr: any).
  void add_value(std::string_view flag, std::string help, std::string expected, ss::fields::Range range,
                 ss::fields::Kind kind, std::span<const std::string_view> choices, const ss::fields::Value& current,
                 bool is_list, std::function<void(const ss::fields::Value&)> set,
                 bool (*accepts)(std::string_view) = nullptr);

  AppInfo info_;
  std::unique_ptr<CLI::App> app_;
  std::string group_ = "Options";
  std::vector<std::unique_ptr<Bound>> bound_;
  std::vector<std::function<void()>> steps_;
  std::map<std::string, std::string> retired_;
  std::map<std::string, std::vector<ss::fields::Value>> lists_;
};

// ---- templates

template <class T>
void CommandLine::number(std::string_view flag, T& target, std::string help, ss::fields::Range range,
                         std::string expected) {
  ss::fields::Value current;
  if constexpr (std::is_same_v<T, int>) current = static_cast<std::int64_t>(target);
  else current = target;
  T* out = &target;
  add_value(flag, std::move(help), std::move(expected), range, ss::fields::detail::kind_of<T>(), {}, current, false,
            [out](const ss::fields::Value& v) {
              if constexpr (std::is_same_v<T, int>) *out = static_cast<int>(std::get<std::int64_t>(v));
              else *out = std::get<T>(v);
            });
}

template <class S>
void CommandLine::fields(std::span<const ss::fields::Field<S>> registry, S& target, std::string_view group,
                         std::vector<std::string_view> lists) {
  for (const ss::fields::Field<S>& f : registry) {
    if (!group.empty() && f.group != group) continue;
    bool is_list = false;
    for (const auto l : lists) is_list = is_list || l == f.name;
    const ss::fields::Field<S>* field = &f;
    add_value("--" + f.flag_name(), std::string(f.help), std::string(f.expected), f.range, f.kind, f.choices,
              f.get(target), is_list, [field, &target](const ss::fields::Value& v) { field->set(target, v); },
              f.accepts);
  }
}

template <class Args, class Finish>
ss::ParsedArgs<Args> CommandLine::parse(int argc, const char* const* argv, Finish&& finish) {
  try {
    if (auto done = parse_tokens(argc, argv)) {
      if (done->first == ss::exit_code::ok) return ss::ParsedArgs<Args>::help(std::move(done->second));
      return ss::ParsedArgs<Args>::error(std::move(done->second));
    }
    apply();
    return ss::ParsedArgs<Args>::run(std::forward<Finish>(finish)());
  } catch (const std::invalid_argument& e) {
    return ss::ParsedArgs<Args>::error(one_line(e.what()));
  }
}

}  // namespace ss::apps
