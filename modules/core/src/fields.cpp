#include "ss/core/fields.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "ss/core/check.hpp"

namespace ss::fields {

namespace {

// The whole text as a number (no leading blanks, sign or trailing text beyond what from_chars takes).
template <class T>
bool whole_number(std::string_view text, T& out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

bool whole_real(std::string_view text, double& out) {
  // strtod takes what from_chars does not in GCC 12 for every form ("1e3", "0x1p3", ".5"); it needs
  // a terminated string and must consume all of it.
  if (text.empty() || text.front() == ' ' || text.front() == '\t' || text.front() == '\n') return false;
  const std::string s(text);
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

std::string_view to_string(Kind k) {
  switch (k) {
    case Kind::Bool: return "bool";
    case Kind::Int: return "int";
    case Kind::Count: return "count";
    case Kind::Real: return "real";
    case Kind::Choice: return "choice";
    case Kind::Text: return "text";
  }
  return "unknown";
}

std::string type_words(Kind kind, std::span<const std::string_view> choices) {
  switch (kind) {
    case Kind::Bool: return "on or off";
    case Kind::Int: return "an integer";
    case Kind::Count: return "a whole number, 0 or more";
    case Kind::Real: return "a finite number";
    case Kind::Choice:
    case Kind::Text: {
      std::string s = "one of ";
      for (std::size_t i = 0; i < choices.size(); ++i) s.append(i ? " | " : "").append(choices[i]);
      return kind == Kind::Text && choices.empty() ? "a text" : s;
    }
  }
  return "a value";
}

Value parse(Kind kind, std::span<const std::string_view> choices, std::string_view text, std::string_view label) {
  const auto bad = [&]() -> Value { fail_arg(label, to_display(text), type_words(kind, choices)); };
  switch (kind) {
    case Kind::Bool:
      if (text == "on" || text == "true" || text == "yes" || text == "1") return true;
      if (text == "off" || text == "false" || text == "no" || text == "0") return false;
      return bad();
    case Kind::Int: {
      std::int64_t v = 0;
      if (!whole_number(text, v) || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) return bad();
      return v;
    }
    case Kind::Count: {
      std::uint64_t v = 0;
      if (!whole_number(text, v)) return bad();
      return v;
    }
    case Kind::Real: {
      double v = 0;
      if (!whole_real(text, v) || !std::isfinite(v)) return bad();
      return v;
    }
    case Kind::Choice:
      for (const std::string_view c : choices) {
        if (c == text) return c;
      }
      return bad();
    case Kind::Text:
      return text;
  }
  return bad();
}

bool in_range(const Spec& spec, Kind kind, const Value& v) {
  double x = 0;
  switch (kind) {
    case Kind::Bool: return true;
    case Kind::Choice: {
      const auto* n = std::get_if<std::string_view>(&v);
      if (!n) return false;
      for (const std::string_view c : spec.choices) {
        if (c == *n) return true;
      }
      return false;
    }
    case Kind::Text: {
      const auto* t = std::get_if<std::string_view>(&v);
      return t && (!spec.accepts || spec.accepts(*t));
    }
    case Kind::Int: {
      const auto i = std::get<std::int64_t>(v);
      if (spec.range.odd && i % 2 == 0) return false;
      if (spec.range.multiple > 0 && i % spec.range.multiple != 0) return false;
      x = static_cast<double>(i);
      break;
    }
    case Kind::Count: x = static_cast<double>(std::get<std::uint64_t>(v)); break;
    case Kind::Real:
      x = std::get<double>(v);
      if (!std::isfinite(x)) return false;
      break;
  }
  const Range& r = spec.range;
  return (r.min_open ? x > r.min : x >= r.min) && (r.max_open ? x < r.max : x <= r.max);
}

std::string display(const Value& v, std::span<const std::string_view> bool_words, bool quote) {
  if (const auto* b = std::get_if<bool>(&v)) {
    if (bool_words.size() == 2) return std::string(bool_words[*b ? 1 : 0]);
    return *b ? "true" : "false";
  }
  if (const auto* i = std::get_if<std::int64_t>(&v)) return to_display(*i);
  if (const auto* c = std::get_if<std::uint64_t>(&v)) return to_display(*c);
  if (const auto* d = std::get_if<double>(&v)) return to_display(*d);
  const auto n = std::get<std::string_view>(v);
  return quote ? to_display(n) : std::string(n);
}

std::string kebab(std::string_view name) {
  std::string s(name);
  for (char& c : s) {
    if (c == '_') c = '-';
  }
  return s;
}

void fail_value(std::string_view name, const Value& v, std::string_view expected) {
  fail_arg(name, display(v), expected);
}

}  // namespace ss::fields
