#include "ss/apps/command_line.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>

#include "ss/apps/outputs.hpp"

#ifndef SS_VERSION
#error "SS_VERSION (the CMake project version) must be defined for ss_app_cli"
#endif

namespace ss::apps {

namespace fields = ss::fields;

namespace {

// Optimal string alignment distance: edits, with a swap of two neighbours counting as one.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

std::string value_name(fields::Kind kind, std::span<const std::string_view> choices, bool is_list) {
  std::string v;
  switch (kind) {
    case fields::Kind::Bool: return "[on|off]";
    case fields::Kind::Int: v = "INT"; break;
    case fields::Kind::Count: v = "N"; break;
    case fields::Kind::Real: v = "X"; break;
    case fields::Kind::Choice:
    case fields::Kind::Text:
      for (std::size_t i = 0; i < choices.size(); ++i) v.append(i ? "|" : "").append(choices[i]);
      if (v.empty()) v = "TEXT";
      break;
  }
  return is_list ? v + "[," + v + "...]" : v;
}

// "a | b" for markdown tables, where '|' must be escaped.
std::string markdown_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

// Appends `text` wrapped at `width` columns, continuation lines indented by `indent`.
void wrap_into(std::string& out, const std::string& text, std::size_t column, std::size_t indent, std::size_t width) {
  std::istringstream words(text);
  std::string w;
  std::size_t col = column;
  bool first = true;
  while (words >> w) {
    if (!first && col + 1 + w.size() > width) {
      out += "\n" + std::string(indent, ' ');
      col = indent;
    } else if (!first) {
      out += ' ';
      ++col;
    }
    out += w;
    col += w.size();
    first = false;
  }
}

}  // namespace

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

std::string_view version() { return SS_VERSION; }

std::string unknown_flag_message(std::string_view typed, const std::vector<std::string>& known) {
  const std::string want = fields::kebab(typed.substr(std::min(typed.find_first_not_of('-'), typed.size())));
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(want, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  std::string msg = "unknown flag " + std::string(typed);
  // Near enough to be a slip: one edit per three letters, at least one.
  if (!best.empty() && best_distance <= std::max<std::size_t>(1, want.size() / 3)) {
    msg += ": did you mean --" + best + "?";
  }
  return msg + " (see --help)";
}

struct CommandLine::Bound {
  FlagDoc doc;
  CLI::Option* option = nullptr;
  bool positional = false;
  bool given = false;
  std::function<void(const std::vector<std::string>&)> apply;  // the results into the target
  // Files: an output's checks, and the paths it names for the distinct-files check.
  enum class Role { None, Input, Output } role = Role::None;
  bool pattern = false;
  std::vector<std::string> extensions;
  std::function<std::vector<std::string>()> paths;
};

CommandLine::CommandLine(AppInfo info) : info_(std::move(info)), app_(std::make_unique<CLI::App>(info_.summary, info_.name)) {
  app_->set_help_flag();  // --help, --version and --help-markdown are answered before CLI11 parses
}

CommandLine::~CommandLine() = default;

void CommandLine::group(std::string title) { group_ = std::move(title); }

CommandLine::Bound& CommandLine::add(std::string_view flag, FlagDoc doc) {
  auto b = std::make_unique<Bound>();
  doc.group = group_;
  doc.flag = std::string(flag);
  b->doc = std::move(doc);
  b->positional = flag.rfind("--", 0) != 0;
  b->option = app_->add_option(std::string(flag));
  b->option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  Bound* raw = b.get();
  bound_.push_back(std::move(b));
  // The bound's own step: its value reaches its target in the order the flags were declared.
  steps_.push_back([raw] {
    if (raw->given && raw->apply) raw->apply(raw->option->results());
  });
  return *raw;
}

void CommandLine::input(std::string_view flag, std::string& target, std::string value, std::string help, bool required) {
  Bound& b = add(flag, {.value = std::move(value), .default_text = target, .help = std::move(help), .required = required});
  b.role = Bound::Role::Input;
  std::string* t = &target;
  b.apply = [t](const std::vector<std::string>& r) { *t = r.back(); };
  b.paths = [t] { return std::vector<std::string>{*t}; };
}

void CommandLine::inputs(std::string_view flag, std::vector<std::string>& target, std::string value, std::string help) {
  Bound& b = add(flag, {.value = std::move(value) + " ...", .help = std::move(help) + " (repeat the flag for several)"});
  b.role = Bound::Role::Input;
  b.option->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  std::vector<std::string>* t = &target;
  b.apply = [t](const std::vector<std::string>& r) { *t = r; };
  b.paths = [t] { return *t; };
}

void CommandLine::output(std::string_view flag, std::string& target, std::string value, std::string help,
                         std::vector<std::string> extensions, bool required, bool pattern) {
  FlagDoc doc{.value = std::move(value), .default_text = target, .help = std::move(help), .required = required};
  if (!extensions.empty()) {
    std::string e;
    for (std::size_t i = 0; i < extensions.size(); ++i) e.append(i ? ", " : "").append(extensions[i]);
    doc.range = e;
  }
  Bound& b = add(flag, std::move(doc));
  b.role = Bound::Role::Output;
  b.pattern = pattern;
  b.extensions = std::move(extensions);
  std::string* t = &target;
  b.apply = [t](const std::vector<std::string>& r) { *t = r.back(); };
  b.paths = [t] { return std::vector<std::string>{*t}; };
}

void CommandLine::positional(std::string_view name, std::string& target, std::string help) {
  std::string upper(name);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  Bound& b = add(name, {.value = "", .help = std::move(help), .required = true});
  b.doc.flag = upper;
  b.role = Bound::Role::Input;
  std::string* t = &target;
  b.apply = [t](const std::vector<std::string>& r) { *t = r.back(); };
  b.paths = [t] { return std::vector<std::string>{*t}; };
}

void CommandLine::flag(std::string_view flag, bool& target, std::string help) {
  Bound& b = add(flag, {.value = "", .help = std::move(help)});
  b.option->expected(0, 1);
  bool* t = &target;
  const std::string label(flag);
  b.apply = [t, label](const std::vector<std::string>& r) {
    *t = r.back().empty() || std::get<bool>(fields::parse(fields::Kind::Bool, {}, r.back(), label));
  };
}

void CommandLine::text(std::string_view flag, std::string& target, std::string value, std::string help,
                       std::string default_text) {
  Bound& b = add(flag, {.value = std::move(value), .default_text = std::move(default_text), .help = std::move(help)});
  std::string* t = &target;
  b.apply = [t](const std::vector<std::string>& r) { *t = r.back(); };
}

void CommandLine::numbers(std::string_view flag, std::vector<double>& target, std::size_t n, std::string value,
                          std::string help) {
  Bound& b = add(flag, {.value = std::move(value), .help = std::move(help)});
  std::vector<double>* t = &target;
  const std::string label(flag);
  b.apply = [t, n, label](const std::vector<std::string>& r) {
    std::vector<double> v;
    std::string item;
    std::istringstream in(r.back());
    const auto bad = [&] {
      return ss::UsageError(label + " = " + ss::to_display(r.back()) + ": expected " + std::to_string(n) +
                            " comma-separated numbers");
    };
    while (std::getline(in, item, ',')) {
      try {
        v.push_back(std::get<double>(fields::parse(fields::Kind::Real, {}, item, label)));
      } catch (const std::invalid_argument&) {
        throw bad();
      }
    }
    if (v.size() != n || (!r.back().empty() && r.back().back() == ',')) throw bad();
    *t = std::move(v);
  };
}

void CommandLine::add_value(std::string_view flag, std::string help, std::string expected, fields::Range range,
                            fields::Kind kind, std::span<const std::string_view> choices, const fields::Value& current,
                            bool is_list, std::function<void(const fields::Value&)> set,
                            bool (*accepts)(std::string_view)) {
  // A boolean's default reads on or off, whatever words its registry gives it elsewhere.
  static constexpr std::string_view kOnOff[] = {"off", "on"};
  FlagDoc doc{.value = value_name(kind, choices, is_list),
              .range = expected,
              .default_text = fields::display(current, kOnOff, false),
              .help = std::move(help)};
  Bound& b = add(flag, std::move(doc));
  if (kind == fields::Kind::Bool) b.option->expected(0, 1);
  const std::string label(flag);
  fields::Spec spec;
  spec.range = range;
  spec.choices = choices;
  spec.accepts = accepts;
  auto owned_expected = std::make_shared<std::string>(std::move(expected));
  std::vector<fields::Value>* list = is_list ? &lists_[label] : nullptr;
  b.apply = [=](const std::vector<std::string>& r) {
    // Each item: its type, then its range, both named by the flag with its dashes.
    std::vector<std::string> items;
    if (is_list) {
      std::string item;
      std::istringstream in(r.back());
      while (std::getline(in, item, ',')) items.push_back(item);
      if (items.empty() || r.back().back() == ',') items.push_back("");
    } else {
      items.push_back(r.back());
    }
    std::vector<fields::Value> values;
    for (const std::string& text : items) {
      const fields::Value v = kind == fields::Kind::Bool && text.empty() ? fields::Value(true)
                                                                          : fields::parse(kind, choices, text, label);
      if (!fields::in_range(spec, kind, v)) ss::fail_arg(label, text, *owned_expected);
      values.push_back(v);
    }
    set(values.front());
    if (list) *list = values;
  };
  if (list) *list = {current};
}

void CommandLine::step(std::function<void()> fn) { steps_.push_back(std::move(fn)); }

void CommandLine::retired(std::string_view flag, std::string message) {
  retired_[std::string(flag.substr(flag.rfind("--", 0) == 0 ? 2 : 0))] = std::move(message);
}

bool CommandLine::given(std::string_view flag) const {
  for (const auto& b : bound_) {
    if (b->doc.flag == flag) return b->given;
  }
  return false;
}

const std::vector<fields::Value>& CommandLine::list(std::string_view flag) const {
  static const std::vector<fields::Value> none;
  const auto it = lists_.find(std::string(flag));
  return it == lists_.end() ? none : it->second;
}

std::optional<std::pair<int, std::string>> CommandLine::parse_tokens(int argc, const char* const* argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  const auto end = std::find(args.begin(), args.end(), "--");
  // --help, --version and --help-markdown answer before anything is checked.
  for (auto it = args.begin(); it != end; ++it) {
    if (*it == "--help" || *it == "-h") return std::pair{ss::exit_code::ok, help()};
    if (*it == "--version") return std::pair{ss::exit_code::ok, info_.name + " " + std::string(version()) + " (stylespheres)\n"};
    if (*it == "--help-markdown" || *it == "--help_markdown") return std::pair{ss::exit_code::ok, markdown()};
  }
  std::set<std::string> known, takes_value;
  std::vector<std::string> known_list;
  for (const auto& b : bound_) {
    if (!b->positional) {
      known.insert(b->doc.flag.substr(2));
      known_list.push_back(b->doc.flag.substr(2));
      if (b->option->get_expected_min() > 0) takes_value.insert(b->doc.flag.substr(2));
    }
  }
  for (const char* h : {"help", "version", "help-markdown"}) known_list.emplace_back(h);
  // Every flag spelt as declared (kebab-case, snake_case taken too), or refused with the nearest one.
  for (auto it = args.begin(); it != end; ++it) {
    std::string& a = *it;
    if (a.rfind("--", 0) == 0) {
      const std::size_t eq = a.find('=');
      const std::string name = a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
      const std::string canonical = fields::kebab(name);
      if (const auto r = retired_.find(canonical); r != retired_.end()) return std::pair{ss::exit_code::usage, r->second};
      if (!known.count(canonical)) return std::pair{ss::exit_code::usage, unknown_flag_message("--" + name, known_list)};
      a = "--" + canonical + (eq == std::string::npos ? "" : a.substr(eq));
      // A flag that takes a value, followed by another flag or by nothing: say so (CLI11 would take
      // the next flag as the value).
      if (eq == std::string::npos && takes_value.count(canonical)) {
        const auto next = it + 1;
        const bool flag_next = next != end && next->rfind("--", 0) == 0 &&
                               known.count(fields::kebab(next->substr(2, next->find('=') - 2)));
        if (next == end || flag_next) {
          return std::pair{ss::exit_code::usage, a + ": expected a value" + (flag_next ? ", not the flag " + *next : "") +
                                                     " (see --help)"};
        }
      }
    } else if (a.size() >= 2 && a[0] == '-' && std::isalpha(static_cast<unsigned char>(a[1]))) {
      return std::pair{ss::exit_code::usage, unknown_flag_message(a, known_list)};
    }
  }
  std::vector<const char*> ptrs{argc > 0 ? argv[0] : info_.name.c_str()};
  for (const auto& a : args) ptrs.push_back(a.c_str());
  try {
    app_->parse(static_cast<int>(ptrs.size()), ptrs.data());
  } catch (const CLI::ExtrasError& e) {
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    return std::pair{ss::exit_code::usage, "unexpected argument" + (colon == std::string::npos ? "" : " " + what.substr(colon + 2)) +
                                               " (see --help)"};
  } catch (const CLI::ParseError& e) {
    return std::pair{ss::exit_code::usage, one_line(e.what()) + " (see --help)"};
  }
  for (auto& b : bound_) b->given = b->option->count() > 0;
  return std::nullopt;
}

void CommandLine::apply() {
  for (const auto& b : bound_) {
    if (b->doc.required && !b->given) throw ss::UsageError(b->doc.flag + " is required (see --help)");
  }
  for (const auto& s : steps_) s();
  // Outputs: each one writable, and no two flags naming one file.
  std::vector<NamedPath> outputs, inputs;
  for (const auto& b : bound_) {
    if (b->role == Bound::Role::None || !b->paths) continue;
    for (const std::string& p : b->paths()) {
      if (!b->given && p.empty()) continue;  // not given, and no default
      if (b->role == Bound::Role::Input) {
        if (p.empty()) throw ss::UsageError(b->doc.flag + ": an empty path");
        inputs.push_back({b->doc.flag, p});
      } else if (!b->pattern) {
        check_output(b->doc.flag, p, b->extensions);
        outputs.push_back({b->doc.flag, p});
      }
    }
  }
  check_distinct(outputs, inputs);
}

std::string CommandLine::help() const {
  std::string out = "Usage: " + info_.usage + "\n" + info_.summary + "\n";
  std::vector<FlagDoc> docs = this->docs();
  for (const auto& [f, h] : std::vector<std::pair<std::string, std::string>>{
           {"--help", "this text"}, {"--version", "the program's version"},
           {"--help-markdown", "the flags as the markdown tables of the app's README"}}) {
    docs.push_back({.group = "Help", .flag = f, .value = "", .help = h});
  }
  std::vector<std::string> groups;
  for (const auto& d : docs) {
    if (std::find(groups.begin(), groups.end(), d.group) == groups.end()) groups.push_back(d.group);
  }
  constexpr std::size_t kColumn = 32, kWidth = 110;
  for (const auto& g : groups) {
    out += "\n" + g + ":\n";
    for (const auto& d : docs) {
      if (d.group != g) continue;
      std::string left = "  " + d.flag + (d.value.empty() ? "" : " " + d.value);
      out += left;
      if (left.size() + 1 >= kColumn) {
        out += "\n" + std::string(kColumn, ' ');
      } else {
        out += std::string(kColumn - left.size(), ' ');
      }
      std::string text = d.help;
      if (!d.range.empty()) text += "; " + d.range;
      if (d.required) text += " (required)";
      if (!d.default_text.empty()) text += " [" + d.default_text + "]";
      wrap_into(out, text, kColumn, kColumn, kWidth);
      out += "\n";
    }
  }
  out += "\nExamples:\n";
  for (const auto& e : info_.examples) out += "  " + e + "\n";
  out += "\nFlags are kebab-case; the snake_case spelling (the options field's name) is taken too. A boolean "
         "flag alone is on; --name on|off sets it either way.\n";
  out += ss::exit_codes_help(info_.exit_codes) + "\n";
  return out;
}

std::vector<FlagDoc> CommandLine::docs() const {
  std::vector<FlagDoc> docs;
  for (const auto& b : bound_) docs.push_back(b->doc);
  return docs;
}

std::string CommandLine::markdown() const {
  const std::vector<FlagDoc> docs = this->docs();
  std::vector<std::string> groups;
  for (const auto& d : docs) {
    if (std::find(groups.begin(), groups.end(), d.group) == groups.end()) groups.push_back(d.group);
  }
  std::string out;
  for (const auto& g : groups) {
    out += "**" + g + "**\n\n| flag | value | default | meaning |\n|---|---|---|---|\n";
    for (const auto& d : docs) {
      if (d.group != g) continue;
      // The value: names each in code, else its placeholder in code, then the range in words.
      std::string value;
      if (d.value.find('|') != std::string::npos) {
        std::string v = d.value, names;
        if (v.rfind("[", 0) == 0) v = v.substr(1, v.size() - 2);
        std::istringstream in(v);
        std::string n;
        while (std::getline(in, n, '|')) names += (names.empty() ? "" : " \\| ") + ("`" + n + "`");
        value = names;
      } else if (!d.value.empty()) {
        value = "`" + d.value + "`";
      }
      if (!d.range.empty()) value += (value.empty() ? "" : ": ") + markdown_escape(d.range);
      const std::string def = d.required ? "required" : d.default_text.empty() ? "" : "`" + d.default_text + "`";
      out += "| `" + d.flag + "` | " + value + " | " + def + " | " + markdown_escape(d.help) + " |\n";
    }
    out += "\n";
  }
  // The exit codes this app can return, in the words of the one table (ss/core/exit_codes.hpp).
  out += "**Exit codes**\n\n| code | meaning |\n|---|---|\n";
  for (const ss::ExitCodeInfo& e : ss::kExitCodes) {
    if (std::find(info_.exit_codes.begin(), info_.exit_codes.end(), e.code) != info_.exit_codes.end()) {
      out += "| " + std::to_string(e.code) + " | " + markdown_escape(e.meaning) + " |\n";
    }
  }
  return out;
}

}  // namespace ss::apps
