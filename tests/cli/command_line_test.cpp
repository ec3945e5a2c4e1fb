// ss::apps::CommandLine on its own: flags from a registry, both spellings, booleans alone or with
// a value, lists, required flags, outputs checked, the nearest-flag message and the markdown table.
#include "ss/apps/command_line.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "ss/apps/outputs.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss::apps {
namespace {

struct Probe {
  bool fast = false;
  int size = 3;
  double weight = 0.5;
};
constexpr std::array kProbe{
    ss::fields::field<&Probe::fast>({.name = "fast", .group = "g", .help = "go fast"}),
    ss::fields::field<&Probe::size>({.name = "size", .group = "g", .help = "a size", .expected = "an odd number from 1 to 9",
                                     .range = {.min = 1, .max = 9, .odd = true}}),
    ss::fields::field<&Probe::weight>({.name = "weight", .group = "g", .help = "a weight", .expected = "0 to 1",
                                       .range = {.min = 0, .max = 1}}),
};

struct Args {
  Probe probe;
  std::string in, out;
  std::vector<double> sizes;
};

AppInfo info() { return {"probe", "a probe", "probe --in IN --out OUT", {0, 2}, {"probe --in a --out b", "probe --help"}}; }

ParsedArgs<Args> parse(std::vector<std::string> words) {
  Args a;
  CommandLine cli(info());
  cli.group("Input");
  cli.input("--in", a.in, "IN", "what is read", true);
  cli.group("Options");
  cli.fields(std::span<const ss::fields::Field<Probe>>(kProbe), a.probe, "", {"size"});
  cli.group("Output");
  cli.output("--out", a.out, "OUT", "what is written", {".png"}, true);
  std::vector<const char*> argv{"probe"};
  for (const auto& w : words) argv.push_back(w.c_str());
  return cli.parse<Args>(static_cast<int>(argv.size()), argv.data(), [&] {
    for (const auto& v : cli.list("--size")) a.sizes.push_back(static_cast<double>(std::get<std::int64_t>(v)));
    return a;
  });
}

std::string error_of(std::vector<std::string> words) {
  const auto p = parse(std::move(words));
  EXPECT_FALSE(p.options);
  EXPECT_EQ(p.exit_code, ss::exit_code::usage);
  return p.text;
}

TEST(CommandLine, RegistryFieldsUnderBothSpellingsBooleansAndLists) {
  auto p = parse({"--in", "a", "--out", "b.png", "--fast", "--size", "5,7", "--weight=0.25"});
  ASSERT_TRUE(p.options) << p.text;
  EXPECT_TRUE(p.options->probe.fast);
  EXPECT_EQ(p.options->probe.size, 5);  // a list's first value
  EXPECT_EQ(p.options->sizes, (std::vector<double>{5, 7}));
  EXPECT_EQ(p.options->probe.weight, 0.25);
  p = parse({"--in", "a", "--out", "b.png", "--fast", "off", "--weight", "1"});
  ASSERT_TRUE(p.options) << p.text;
  EXPECT_FALSE(p.options->probe.fast);
  EXPECT_EQ(p.options->sizes, (std::vector<double>{3}));  // not given: the default
  p = parse({"--in", "a", "--out", "b.png", "--weight", "0.1", "--weight", "0.2"});  // the last one given
  ASSERT_TRUE(p.options) << p.text;
  EXPECT_EQ(p.options->probe.weight, 0.2);
}

TEST(CommandLine, RefusalsNameTheFlag) {
  EXPECT_EQ(error_of({"--out", "b.png"}), "--in is required (see --help)");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "--size", "4"}), "--size = 4: expected an odd number from 1 to 9");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "--size", "3,"}), "--size = '': expected an integer");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "--weight", "2"}), "--weight = 2: expected 0 to 1");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "--fast", "sometimes"}), "--fast = 'sometimes': expected on or off");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.jpg"}), "--out 'b.jpg': extension '.jpg': expected .png");
  EXPECT_EQ(error_of({"--in", "a.png", "--out", "a.png"}), "--out 'a.png': names the file --in reads");
  EXPECT_EQ(error_of({"--in", "a", "--out", "nowhere/b.png"}), "--out 'nowhere/b.png': folder 'nowhere' does not exist");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "--wieght", "1"}), "unknown flag --wieght: did you mean --weight? (see --help)");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "-x"}), "unknown flag -x (see --help)");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "stray"}), "unexpected argument stray (see --help)");
  EXPECT_EQ(error_of({"--in", "--out", "b.png"}), "--in: expected a value, not the flag --out (see --help)");
  EXPECT_EQ(error_of({"--out", "b.png", "--in"}), "--in: expected a value (see --help)");
  EXPECT_EQ(error_of({"--in", "a", "--out", "b.png", "--weight", "-0.5"}), "--weight = -0.5: expected 0 to 1");
}

TEST(CommandLine, HelpVersionAndMarkdownAnswerBeforeAnyCheck) {
  auto p = parse({"--bogus", "--help"});
  ASSERT_FALSE(p.options);
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_NE(p.text.find("\nOptions:\n  --fast [on|off]"), std::string::npos) << p.text;
  EXPECT_NE(p.text.find("--size INT[,INT...]"), std::string::npos) << p.text;
  EXPECT_NE(p.text.find("an odd number from 1 to 9 [3]"), std::string::npos) << p.text;
  EXPECT_NE(p.text.find("Exit codes: 0 ok, 2 bad or contradicting flags.\n"), std::string::npos) << p.text;
  p = parse({"--version"});
  EXPECT_EQ(p.text, std::string("probe ") + std::string(version()) + " (stylespheres)\n");
  p = parse({"--help-markdown"});
  EXPECT_NE(p.text.find("| `--size` | `INT[,INT...]`: an odd number from 1 to 9 | `3` | a size |"), std::string::npos)
      << p.text;
  EXPECT_NE(p.text.find("| `--in` | `IN` | required | what is read |"), std::string::npos) << p.text;
  EXPECT_NE(p.text.find("| 2 | usage:"), std::string::npos) << p.text;
  EXPECT_EQ(p.text.find("| 3 |"), std::string::npos) << "only the app's own exit codes";
}

TEST(CommandLine, NearestFlagOnlyWhenNearEnough) {
  const std::vector<std::string> known{"width", "height", "tone-weight"};
  EXPECT_EQ(unknown_flag_message("--widht", known), "unknown flag --widht: did you mean --width? (see --help)");
  EXPECT_EQ(unknown_flag_message("--tone_weigth", known), "unknown flag --tone_weigth: did you mean --tone-weight? (see --help)");
  EXPECT_EQ(unknown_flag_message("--colour", known), "unknown flag --colour (see --help)");
  EXPECT_EQ(unknown_flag_message("--wd", known), "unknown flag --wd (see --help)");  // too short to guess
}

TEST(Outputs, FoldersExtensionsAndDistinctFiles) {
  ss::testing::TempDir dir;
  const std::vector<std::string> png{".png"};
  EXPECT_NO_THROW(check_output("--out", dir.file("a.PNG"), png));
  EXPECT_THROW(check_output("--out", dir.file("no/a.png"), png), ss::UsageError);
  EXPECT_THROW(check_output("--out", dir.path().string(), {}), ss::UsageError);  // a folder
  EXPECT_THROW(check_output("--out", "", {}), ss::UsageError);
  EXPECT_NO_THROW(check_output_folder("--dump", dir.file("new")));
  EXPECT_THROW(check_output_folder("--dump", dir.file("no/new")), ss::UsageError);
  EXPECT_THROW(check_output_folder("--dump", dir.write("f", "x")), ss::UsageError);  // a file
  EXPECT_THROW(check_distinct({{"--out", dir.file("a.png")}, {"--stats", dir.file("./a.png")}}, {}), ss::UsageError);
  EXPECT_THROW(check_distinct({{"--out", dir.file("a.png")}}, {{"--in", dir.file("x/../a.png")}}), ss::UsageError);
  EXPECT_NO_THROW(check_distinct({{"--out", dir.file("a.png")}, {"--stats", ""}}, {{"--in", dir.file("b.png")}}));
  EXPECT_EQ(lower_extension("a/B.PNG"), ".png");
}

}  // namespace
}  // namespace ss::apps
