// What every field registry (ss/core/fields.hpp) must satisfy, as GoogleTest checks a module's test
// calls with its own registry:
//   expect_registry_covers_struct: one entry per member (the aggregate's arity), names and flags
//     unique, and setting each entry to a non-default value changes that entry and no other, so no
//     two entries share a member and none is left out;
//   expect_check_follows_ranges: the struct's check() refuses, naming the field, a value just
//     outside each bound (and an even value of an odd field, a value between the multiples of a
//     `multiple` field), and takes the closed bounds.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ss/core/fields.hpp"

namespace ss::testing {

// A value of the field's kind, in its range, different from `current` (nullopt when none exists).
template <class S>
std::optional<fields::Value> other_value(const fields::Field<S>& f, const fields::Value& current) {
  using fields::Kind;
  switch (f.kind) {
    case Kind::Bool: return !std::get<bool>(current);
    case Kind::Choice:
    case Kind::Text: {  // a text: one of its forms that is itself a value
      if (f.choices.size() < 2) return std::nullopt;
      for (const auto c : f.choices) {
        if (c != std::get<std::string_view>(current) && fields::in_range(f, f.kind, c)) return c;
      }
      return std::nullopt;
    }
    case Kind::Count: return std::get<std::uint64_t>(current) + 1;
    case Kind::Int: {
      const auto d = std::get<std::int64_t>(current);
      const std::int64_t m = f.range.multiple > 0 ? f.range.multiple : 1;
      for (const std::int64_t c : {d + 2 * m, d - 2 * m, d + m, d - m}) {
        if (fields::in_range(f, f.kind, c)) return c;
      }
      return std::nullopt;
    }
    case Kind::Real: {
      const double d = std::get<double>(current), lo = f.range.min, hi = f.range.max;
      std::vector<double> tries = {d + 1, d - 1, d / 2, d * 2 + 0.5};
      if (std::isfinite(lo) && std::isfinite(hi)) tries.push_back((lo + hi) / 2);
      for (const double c : tries) {
        if (c != d && fields::in_range(f, f.kind, c)) return c;
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

template <class S>
void expect_registry_covers_struct(std::span<const fields::Field<S>> registry) {
  EXPECT_EQ(registry.size(), fields::aggregate_arity<S>()) << "a member without a registry entry, or one too many";
  std::set<std::string> names, flags;
  for (const auto& f : registry) {
    EXPECT_TRUE(names.insert(std::string(f.name)).second) << "name twice: " << f.name;
    EXPECT_TRUE(flags.insert(f.flag_name()).second) << "flag twice: " << f.flag_name();
    EXPECT_FALSE(f.group.empty()) << f.name;
    EXPECT_FALSE(f.help.empty()) << f.name;
  }
  const S defaults{};
  for (std::size_t i = 0; i < registry.size(); ++i) {
    const auto& f = registry[i];
    const auto v = other_value(f, f.get(defaults));
    ASSERT_TRUE(v.has_value()) << f.name << ": no other value in its range";
    S s{};
    f.set(s, *v);
    EXPECT_EQ(f.get(s), *v) << f.name << ": set() then get() differ";
    for (std::size_t j = 0; j < registry.size(); ++j) {
      if (j == i) continue;
      EXPECT_EQ(registry[j].get(s), registry[j].get(defaults)) << "setting " << f.name << " changed " << registry[j].name;
    }
  }
}

template <class S>
void expect_check_follows_ranges(std::span<const fields::Field<S>> registry, const std::function<void(const S&)>& check) {
  using fields::Kind;
  const auto refused = [&](const S& s, std::string_view name) {
    try {
      check(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).rfind(std::string(name) + " = ", 0) == 0;
    }
    return false;
  };
  const auto taken = [&](const S& s) {
    try {
      check(s);
    } catch (const std::invalid_argument&) {
      return false;
    }
    return true;
  };
  for (const auto& f : registry) {
    if (f.kind != Kind::Int && f.kind != Kind::Real) continue;
    SCOPED_TRACE(std::string(f.name));
    const auto value = [&](double x) -> fields::Value {
      if (f.kind == Kind::Int) return static_cast<std::int64_t>(x);
      return x;
    };
    const double step = f.kind == Kind::Int ? (f.range.multiple > 0 ? f.range.multiple : f.range.odd ? 2 : 1) : 1e-9;
    for (const bool low : {true, false}) {
      const double bound = low ? f.range.min : f.range.max;
      const bool open = low ? f.range.min_open : f.range.max_open;
      if (!std::isfinite(bound)) continue;
      const double outside = open ? bound : bound + (low ? -step : step) * std::max(1.0, std::abs(bound) * (f.kind == Kind::Real));
      S s{};
      f.set(s, value(outside));
      EXPECT_TRUE(refused(s, f.name)) << "check() takes " << outside;
      if (!open) {
        S at{};
        f.set(at, value(bound));
        EXPECT_TRUE(taken(at)) << "check() refuses the bound " << bound;
      }
    }
    if (f.kind == Kind::Real) {
      S s{};
      f.set(s, std::nan(""));
      EXPECT_TRUE(refused(s, f.name)) << "check() takes nan";
    }
    if (f.range.multiple > 1) {
      S s{};
      f.set(s, value(f.range.min + 1));
      EXPECT_TRUE(refused(s, f.name)) << "check() takes a value that is not a multiple of " << f.range.multiple;
    }
    if (f.range.odd) {
      S s{};
      f.set(s, value(f.range.min + 1));
      EXPECT_TRUE(refused(s, f.name)) << "check() takes an even value";
    }
  }
}

}  // namespace ss::testing
