// A field registry: an options struct's fields listed once, each with its name, kind, group, help,
// range and (for enums) accepted names, and typed access to the member. The command lines, the
// stats JSON, the Python attributes, check() and the docs' option tables all read the same list,
// so adding an option is one line in its registry.
//
//   constexpr std::array kFields{
//       ss::fields::field<&Options::window>({.name = "window", .group = "search", .help = "search window, px",
//                                            .expected = "an odd number from 1 to 31",
//                                            .range = {.min = 1, .max = 31, .odd = true}}),
//       ...};
//
// A registry is a constexpr array: no static initialisation at start-up.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

namespace ss::fields {

// bool; int; a count (std::uint64_t, e.g. a seed); a real (double, always finite); an enum, by name;
// a text (std::string) in one of the forms its Spec accepts (a background such as color:#rrggbb).
enum class Kind { Bool, Int, Count, Real, Choice, Text };

// "bool", "int", "count", "real", "choice", "text".
std::string_view to_string(Kind k);

// A field's value as the registry reads and writes it. A choice is its name (a view of the
// registry's own names, never of the caller's text); a text is a view of the struct's string (or
// of the caller's text, which set() copies); Int fields hold their int in an int64.
using Value = std::variant<bool, std::int64_t, std::uint64_t, double, std::string_view>;

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// Bounds on a number, closed unless marked open; `odd` for window sizes, `multiple` (an Int a
// multiple of it, 0 = any) for bits per channel. Reals must be finite.
struct Range {
  double min = -kUnbounded;
  double max = kUnbounded;
  bool min_open = false;
  bool max_open = false;
  bool odd = false;
  int multiple = 0;
};

// What a registry entry says about its field, apart from the member it reaches.
struct Spec {
  std::string_view name = {};      // the member's name: JSON key, Python attribute, check()'s message
  std::string_view flag = {};      // CLI flag without dashes, kebab-case; "" = the name with '-' for '_'
  std::string_view group = {};     // the --help section, docs table and stats object it belongs to
  std::string_view help = {};      // one line
  std::string_view expected = {};  // check()'s words for a value out of range ("an odd number from 1 to 31")
  Range range = {};
  // Choice: the names, indexed by the enum's value. Bool: optional words for false and true
  // ({"off", "on"}) used in JSON and docs instead of true/false. Text: its forms, for --help and
  // the docs ("paper", "color:#rrggbb").
  std::span<const std::string_view> choices = {};
  // Text: whether a text is one of its values (nullptr: any text is).
  bool (*accepts)(std::string_view) = nullptr;
};

template <class S>
struct Field : Spec {
  Kind kind = Kind::Int;
  Value (*read)(const S&) = nullptr;     // a Choice reads as its index (std::int64_t)
  void (*write)(S&, const Value&) = nullptr;  // a Choice is written from its index

  // The field's value; a Choice as its name ("unknown" for an enum value without one).
  Value get(const S& s) const;
  // Sets the field from a value of its kind (a Choice from one of its names, an Int from an
  // int64 that fits an int). Throws std::invalid_argument naming the field otherwise.
  void set(S& s, const Value& v) const;
  // The CLI flag without dashes.
  std::string flag_name() const;
};

namespace detail {

template <class M>
struct member_of;
template <class S, class T>
struct member_of<T S::*> {
  using owner = S;
  using type = T;
};

template <class T>
constexpr Kind kind_of() {
  if constexpr (std::is_same_v<T, bool>) return Kind::Bool;
  else if constexpr (std::is_same_v<T, int>) return Kind::Int;
  else if constexpr (std::is_same_v<T, std::uint64_t>) return Kind::Count;
  else if constexpr (std::is_same_v<T, double>) return Kind::Real;
  else if constexpr (std::is_enum_v<T>) return Kind::Choice;
  else if constexpr (std::is_same_v<T, std::string>) return Kind::Text;
  else static_assert(!sizeof(T), "a registry field is bool, int, std::uint64_t, double, an enum or std::string");
}

}  // namespace detail

// The registry entry of `Member` (a pointer to a data member): its kind follows the member's type.
template <auto Member>
constexpr Field<typename detail::member_of<decltype(Member)>::owner> field(const Spec& spec) {
  using S = typename detail::member_of<decltype(Member)>::owner;
  using T = typename detail::member_of<decltype(Member)>::type;
  Field<S> f;
  static_cast<Spec&>(f) = spec;
  f.kind = detail::kind_of<T>();
  f.read = [](const S& s) -> Value {
    if constexpr (std::is_enum_v<T>) return static_cast<std::int64_t>(s.*Member);
    else if constexpr (std::is_same_v<T, int>) return static_cast<std::int64_t>(s.*Member);
    else if constexpr (std::is_same_v<T, std::string>) return std::string_view(s.*Member);
    else return s.*Member;
  };
  f.write = [](S& s, const Value& v) {
    if constexpr (std::is_enum_v<T> || std::is_same_v<T, int>) s.*Member = static_cast<T>(std::get<std::int64_t>(v));
    else if constexpr (std::is_same_v<T, std::string>) s.*Member = std::string(std::get<std::string_view>(v));
    else s.*Member = std::get<T>(v);
  };
  return f;
}

// Text to a value of `kind`: bool on|off|true|false|yes|no|1|0; int, count and real as C numbers
// written in full; a choice one of `choices`; a text as it is (a view of `text`; in_range() says
// whether its Spec accepts it). Throws std::invalid_argument
// "<label> = '<text>': expected <the kind's words>" (label: a flag with its dashes, or a name).
Value parse(Kind kind, std::span<const std::string_view> choices, std::string_view text, std::string_view label);

// "an integer", "a number", "one of a | b", ...: what `parse` expects of a kind.
std::string type_words(Kind kind, std::span<const std::string_view> choices);

// Whether `v` (of the field's kind) is inside the range: finite for reals, odd or a multiple when
// asked; a text one its Spec accepts.
bool in_range(const Spec& spec, Kind kind, const Value& v);

// A value as text: numbers as C++ streams them, bool as its words or true/false, a choice quoted
// when `quote` (as check()'s messages show it).
std::string display(const Value& v, std::span<const std::string_view> bool_words = {}, bool quote = true);

// The field of `fields` named `name` (its registry name, not its flag), or nullptr.
template <class S>
const Field<S>* find(std::span<const Field<S>> fields, std::string_view name) {
  for (const Field<S>& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

// "weld_tolerance" -> "weld-tolerance".
std::string kebab(std::string_view name);

// Throws std::invalid_argument "<name> = <value>: expected <expected>" for the first field of
// `fields` (in their order) whose value in `s` is out of its range or an unnamed enum value.
template <class S>
void check(std::span<const Field<S>> fields, const S& s);

// Aggregate arity: how many members `T` has (for the tests that every field is registered).
namespace detail {
struct any_member {
  template <class T>
  constexpr operator T() const noexcept;
};
template <class T, class... A>
constexpr std::size_t arity() {
  if constexpr (requires { T{A{}..., any_member{}}; }) return arity<T, A..., any_member>();
  else return sizeof...(A);
}
}  // namespace detail
template <class T>
constexpr std::size_t aggregate_arity() {
  static_assert(std::is_aggregate_v<T>);
  return detail::arity<T>();
}

// ---- implementation of the templates

[[noreturn]] void fail_value(std::string_view name, const Value& v, std::string_view expected);

template <class S>
Value Field<S>::get(const S& s) const {
  const Value v = read(s);
  if (kind != Kind::Choice) return v;
  const auto i = std::get<std::int64_t>(v);
  return i >= 0 && static_cast<std::size_t>(i) < choices.size() ? choices[static_cast<std::size_t>(i)]
                                                                 : std::string_view("unknown");
}

template <class S>
void Field<S>::set(S& s, const Value& v) const {
  switch (kind) {
    case Kind::Choice: {
      if (const auto* n = std::get_if<std::string_view>(&v)) {
        for (std::size_t i = 0; i < choices.size(); ++i) {
          if (choices[i] == *n) return write(s, static_cast<std::int64_t>(i));
        }
      }
      fail_value(name, v, type_words(kind, choices));
    }
    case Kind::Int: {
      const auto* i = std::get_if<std::int64_t>(&v);
      if (!i || *i < std::numeric_limits<int>::min() || *i > std::numeric_limits<int>::max()) {
        fail_value(name, v, type_words(kind, choices));
      }
      return write(s, v);
    }
    case Kind::Bool:
      if (!std::holds_alternative<bool>(v)) fail_value(name, v, type_words(kind, choices));
      return write(s, v);
    case Kind::Count:
      if (!std::holds_alternative<std::uint64_t>(v)) fail_value(name, v, type_words(kind, choices));
      return write(s, v);
    case Kind::Real:
      if (!std::holds_alternative<double>(v)) fail_value(name, v, type_words(kind, choices));
      return write(s, v);
    case Kind::Text:
      if (!std::holds_alternative<std::string_view>(v)) fail_value(name, v, expected);
      if (!in_range(*this, kind, v)) fail_value(name, v, expected);
      return write(s, v);
  }
}

template <class S>
std::string Field<S>::flag_name() const {
  return flag.empty() ? kebab(name) : std::string(flag);
}

template <class S>
void check(std::span<const Field<S>> fields, const S& s) {
  for (const Field<S>& f : fields) {
    const Value v = f.read(s);
    if (f.kind == Kind::Choice) {
      const auto i = std::get<std::int64_t>(v);
      if (i < 0 || static_cast<std::size_t>(i) >= f.choices.size()) fail_value(f.name, v, type_words(f.kind, f.choices));
    } else if (!in_range(f, f.kind, v)) {
      fail_value(f.name, v, f.expected);
    }
  }
}

}  // namespace ss::fields
