#include "ss/core/fields.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "ss/core/fields_json.hpp"

namespace ss::fields {
namespace {

enum class Colour { Red, Green };

// A small options struct with one member of every kind.
struct Probe {
  bool on = true;
  int size = 3;
  std::uint64_t seed = 0;
  double weight = 0.5;
  Colour colour = Colour::Red;
};

constexpr std::array<std::string_view, 2> kColours{"red", "green"};
constexpr std::array<std::string_view, 2> kOnOff{"off", "on"};

constexpr std::array kProbe{
    field<&Probe::on>({.name = "on", .group = "a", .help = "a switch", .choices = kOnOff}),
    field<&Probe::size>({.name = "size", .group = "a", .help = "odd size", .expected = "an odd number from 1 to 9",
                         .range = {.min = 1, .max = 9, .odd = true}}),
    field<&Probe::seed>({.name = "seed", .group = "b", .help = "a seed"}),
    field<&Probe::weight>({.name = "weight", .flag = "the-weight", .group = "b", .help = "a weight",
                           .expected = "a weight in (0, 1]", .range = {.min = 0, .max = 1, .min_open = true}}),
    field<&Probe::colour>({.name = "colour", .group = "b", .help = "a colour", .choices = kColours}),
};
constexpr std::span<const Field<Probe>> kFields{kProbe};

std::string message(const auto& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Fields, KindsFollowTheMembersTypes) {
  EXPECT_EQ(kProbe[0].kind, Kind::Bool);
  EXPECT_EQ(kProbe[1].kind, Kind::Int);
  EXPECT_EQ(kProbe[2].kind, Kind::Count);
  EXPECT_EQ(kProbe[3].kind, Kind::Real);
  EXPECT_EQ(kProbe[4].kind, Kind::Choice);
  static_assert(aggregate_arity<Probe>() == 5);
  EXPECT_EQ(kProbe[3].flag_name(), "the-weight");
  EXPECT_EQ(kProbe[2].flag_name(), "seed");
  EXPECT_EQ(kebab("weld_tolerance"), "weld-tolerance");
}

TEST(Fields, GetAndSetReachTheirMemberOnly) {
  Probe p;
  kProbe[0].set(p, false);
  kProbe[1].set(p, std::int64_t{7});
  kProbe[2].set(p, std::uint64_t{1} << 63);
  kProbe[3].set(p, 0.25);
  kProbe[4].set(p, std::string_view("green"));
  EXPECT_FALSE(p.on);
  EXPECT_EQ(p.size, 7);
  EXPECT_EQ(p.seed, std::uint64_t{1} << 63);
  EXPECT_EQ(p.weight, 0.25);
  EXPECT_EQ(p.colour, Colour::Green);
  EXPECT_EQ(std::get<std::string_view>(kProbe[4].get(p)), "green");
  // Wrong kinds, an int that does not fit, an unknown name: refused naming the field.
  EXPECT_EQ(message([&] { kProbe[4].set(p, std::string_view("blue")); }), "colour = 'blue': expected one of red | green");
  EXPECT_NE(message([&] { kProbe[1].set(p, std::int64_t{1} << 40); }).find("size = 1099511627776"), std::string::npos);
  EXPECT_NE(message([&] { kProbe[3].set(p, std::int64_t{1}); }).find("weight"), std::string::npos);
  EXPECT_EQ(p.colour, Colour::Green);
}

TEST(Fields, FindTakesTheRegistryNameNotTheFlag) {
  ASSERT_NE(find(kFields, "weight"), nullptr);
  EXPECT_EQ(find(kFields, "weight"), &kProbe[3]);
  EXPECT_EQ(find(kFields, "colour"), &kProbe[4]);
  EXPECT_EQ(find(kFields, "the-weight"), nullptr);
  EXPECT_EQ(find(kFields, ""), nullptr);
}

TEST(Fields, ParseSaysWhatTypeWasExpected) {
  const std::span<const std::string_view> none;
  EXPECT_EQ(std::get<std::int64_t>(parse(Kind::Int, none, "-12", "--size")), -12);
  EXPECT_EQ(std::get<double>(parse(Kind::Real, none, "1e3", "--w")), 1000.0);
  EXPECT_EQ(std::get<double>(parse(Kind::Real, none, ".5", "--w")), 0.5);
  EXPECT_EQ(std::get<std::uint64_t>(parse(Kind::Count, none, "18446744073709551615", "--seed")), ~std::uint64_t{0});
  EXPECT_TRUE(std::get<bool>(parse(Kind::Bool, none, "on", "--x")));
  EXPECT_FALSE(std::get<bool>(parse(Kind::Bool, none, "false", "--x")));
  EXPECT_EQ(std::get<std::string_view>(parse(Kind::Choice, kColours, "green", "--colour")), "green");
  EXPECT_EQ(message([&] { parse(Kind::Int, none, "abc", "--width"); }), "--width = 'abc': expected an integer");
  EXPECT_EQ(message([&] { parse(Kind::Int, none, "3.5", "--width"); }), "--width = '3.5': expected an integer");
  EXPECT_EQ(message([&] { parse(Kind::Int, none, "99999999999", "--threads"); }),
            "--threads = '99999999999': expected an integer");
  EXPECT_EQ(message([&] { parse(Kind::Count, none, "-1", "--seed"); }), "--seed = '-1': expected a whole number, 0 or more");
  EXPECT_EQ(message([&] { parse(Kind::Real, none, "nan", "--fov"); }), "--fov = 'nan': expected a finite number");
  EXPECT_EQ(message([&] { parse(Kind::Real, none, "1.5x", "--fov"); }), "--fov = '1.5x': expected a finite number");
  EXPECT_EQ(message([&] { parse(Kind::Real, none, " 1", "--fov"); }), "--fov = ' 1': expected a finite number");
  EXPECT_EQ(message([&] { parse(Kind::Real, none, "", "--fov"); }), "--fov = '': expected a finite number");
  EXPECT_EQ(message([&] { parse(Kind::Bool, none, "maybe", "--x"); }), "--x = 'maybe': expected on or off");
  EXPECT_EQ(message([&] { parse(Kind::Choice, kColours, "Red", "--colour"); }),
            "--colour = 'Red': expected one of red | green");
}

TEST(Fields, RangesAreClosedOpenOddAndFinite) {
  const Spec& size = kProbe[1];
  EXPECT_TRUE(in_range(size, Kind::Int, std::int64_t{1}));
  EXPECT_TRUE(in_range(size, Kind::Int, std::int64_t{9}));
  EXPECT_FALSE(in_range(size, Kind::Int, std::int64_t{4}));
  EXPECT_FALSE(in_range(size, Kind::Int, std::int64_t{11}));
  EXPECT_FALSE(in_range(size, Kind::Int, std::int64_t{-1}));
  const Spec& w = kProbe[3];
  EXPECT_FALSE(in_range(w, Kind::Real, 0.0));
  EXPECT_TRUE(in_range(w, Kind::Real, 1e-300));
  EXPECT_TRUE(in_range(w, Kind::Real, 1.0));
  EXPECT_FALSE(in_range(w, Kind::Real, std::nan("")));
  EXPECT_TRUE(in_range(kProbe[2], Kind::Count, ~std::uint64_t{0}));
}

TEST(Fields, CheckNamesTheFirstBadFieldWithItsWords) {
  Probe p;
  EXPECT_NO_THROW(check(kFields, p));
  p.size = 4;
  EXPECT_EQ(message([&] { check(kFields, p); }), "size = 4: expected an odd number from 1 to 9");
  p = {};
  p.weight = 0;
  EXPECT_EQ(message([&] { check(kFields, p); }), "weight = 0: expected a weight in (0, 1]");
  p = {};
  p.colour = static_cast<Colour>(7);
  EXPECT_EQ(message([&] { check(kFields, p); }), "colour = 7: expected one of red | green");
}

TEST(Fields, JsonValuesAndDescriptions) {
  Probe p;
  p.on = false;
  const nlohmann::json j = to_json(kFields, p);
  EXPECT_EQ(j.dump(), R"({"colour":"red","on":"off","seed":0,"size":3,"weight":0.5})");
  EXPECT_EQ(to_json(kFields, p, "a").dump(), R"({"on":"off","size":3})");
  const nlohmann::json d = describe(kFields);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[1]["name"], "size");
  EXPECT_EQ(d[1]["flag"], "--size");
  EXPECT_EQ(d[1]["type"], "int");
  EXPECT_EQ(d[1]["default"], 3);
  EXPECT_EQ(d[1]["min"], 1.0);
  EXPECT_EQ(d[1]["max"], 9.0);
  EXPECT_EQ(d[1]["odd"], true);
  EXPECT_TRUE(d[2]["min"].is_null());
  EXPECT_EQ(d[3]["flag"], "--the-weight");
  EXPECT_EQ(d[3]["min_open"], true);
  EXPECT_EQ(d[4]["choices"], nlohmann::json({"red", "green"}));
  EXPECT_EQ(d[4]["default"], "red");
  EXPECT_TRUE(d[3]["choices"].is_null());
}

// A text in the forms its spec accepts, and an int that must be a multiple of its step.
struct Sheet {
  std::string ground = "plain";
  int bits = 8;
};

bool is_ground(std::string_view s) { return s == "plain" || s == "dotted" || s.substr(0, 5) == "tint:"; }
constexpr std::array<std::string_view, 3> kGrounds{"plain", "dotted", "tint:N"};
constexpr std::array kSheetFields{
    field<&Sheet::ground>({.name = "ground", .group = "c", .help = "a ground", .expected = "plain, dotted or tint:N",
                           .choices = kGrounds, .accepts = is_ground}),
    field<&Sheet::bits>({.name = "bits", .group = "c", .help = "bits", .expected = "8 or 16",
                         .range = {.min = 8, .max = 16, .multiple = 8}}),
};
constexpr std::span<const Field<Sheet>> kSheet{kSheetFields};

TEST(Fields, TextsTakeWhatTheirSpecAcceptsAndMultiplesTheirSteps) {
  EXPECT_EQ(kSheet[0].kind, Kind::Text);
  Sheet s;
  kSheet[0].set(s, std::string_view("tint:3"));
  EXPECT_EQ(s.ground, "tint:3");
  EXPECT_EQ(std::get<std::string_view>(kSheet[0].get(s)), "tint:3");
  EXPECT_EQ(message([&] { kSheet[0].set(s, std::string_view("wavy")); }), "ground = 'wavy': expected plain, dotted or tint:N");
  EXPECT_EQ(message([&] { kSheet[0].set(s, std::int64_t{3}); }), "ground = 3: expected plain, dotted or tint:N");
  EXPECT_EQ(s.ground, "tint:3");
  EXPECT_EQ(std::get<std::string_view>(parse(Kind::Text, kGrounds, "wavy", "--ground")), "wavy");  // in_range judges it
  EXPECT_FALSE(in_range(kSheet[0], Kind::Text, std::string_view("wavy")));
  EXPECT_TRUE(in_range(kSheet[0], Kind::Text, std::string_view("dotted")));
  EXPECT_TRUE(in_range(kSheet[1], Kind::Int, std::int64_t{16}));
  EXPECT_FALSE(in_range(kSheet[1], Kind::Int, std::int64_t{12}));
  EXPECT_FALSE(in_range(kSheet[1], Kind::Int, std::int64_t{0}));
  EXPECT_FALSE(in_range(kSheet[1], Kind::Int, std::int64_t{24}));
  s = {};
  s.bits = 12;
  EXPECT_EQ(message([&] { check(kSheet, s); }), "bits = 12: expected 8 or 16");
  s = {};
  s.ground = "wavy";
  EXPECT_EQ(message([&] { check(kSheet, s); }), "ground = 'wavy': expected plain, dotted or tint:N");
  EXPECT_EQ(to_json(kSheet, Sheet{}).dump(), R"({"bits":8,"ground":"plain"})");
  const nlohmann::json d = describe(kSheet);
  EXPECT_EQ(d[0]["type"], "text");
  EXPECT_EQ(d[0]["default"], "plain");
  EXPECT_EQ(d[0]["choices"], nlohmann::json({"plain", "dotted", "tint:N"}));
  EXPECT_EQ(type_words(Kind::Text, {}), "a text");
}

}  // namespace
}  // namespace ss::fields
