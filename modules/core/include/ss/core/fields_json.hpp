// A registry's fields as JSON: the values of one struct (for --stats and reports) and the
// description of every field (for a studio's controls and the docs).
#pragma once

#include <cmath>
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

#include "ss/core/fields.hpp"

namespace ss::fields {

// A value as JSON: numbers as numbers, a choice as its name, a bool as its words when it has them
// ({"off", "on"}), else true/false.
inline nlohmann::json to_json(const Value& v, std::span<const std::string_view> bool_words = {}) {
  if (const auto* b = std::get_if<bool>(&v)) {
    if (bool_words.size() == 2) return std::string(bool_words[*b ? 1 : 0]);
    return *b;
  }
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* c = std::get_if<std::uint64_t>(&v)) return *c;
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return std::string(std::get<std::string_view>(v));
}

// {name: value} for the fields of `group` ("" = every field).
template <class S>
nlohmann::json to_json(std::span<const Field<S>> fields, const S& s, std::string_view group = "") {
  nlohmann::json j = nlohmann::json::object();
  for (const Field<S>& f : fields) {
    if (group.empty() || f.group == group) j[std::string(f.name)] = to_json(f.get(s), f.kind == Kind::Bool ? f.choices : decltype(f.choices){});
  }
  return j;
}

// One object per field: name, flag, type, default (the value in `defaults`), min, max (null when
// unbounded), min_open, max_open, odd, group, help, expected and choices (a choice's names or a
// text's forms, else null).
template <class S>
nlohmann::json describe(std::span<const Field<S>> fields, const S& defaults = S{}) {
  nlohmann::json list = nlohmann::json::array();
  for (const Field<S>& f : fields) {
    const bool number = f.kind == Kind::Int || f.kind == Kind::Count || f.kind == Kind::Real;
    const auto bound = [&](double x) { return number && std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    nlohmann::json d = {{"name", f.name},
                        {"flag", "--" + f.flag_name()},
                        {"type", to_string(f.kind)},
                        {"default", to_json(f.get(defaults))},
                        {"min", bound(f.range.min)},
                        {"max", bound(f.range.max)},
                        {"min_open", number && f.range.min_open},
                        {"max_open", number && f.range.max_open},
                        {"odd", f.range.odd},
                        {"group", f.group},
                        {"help", f.help},
                        {"expected", f.expected}};
    d["choices"] = f.kind == Kind::Choice || f.kind == Kind::Text
                       ? nlohmann::json(std::vector<std::string>(f.choices.begin(), f.choices.end()))
                       : nlohmann::json();
    list.push_back(d);
  }
  return list;
}

}  // namespace ss::fields
