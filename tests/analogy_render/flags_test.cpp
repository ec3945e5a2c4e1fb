// analogy_render's command line: every registry field is a flag under both spellings and lands in
// --stats as given; the help, --version, the nearest-flag suggestion and typed conversion messages.
#include <gtest/gtest.h>

#include <charconv>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inputs.hpp"
#include "ss/core/fields_json.hpp"
#include "ss/synth/options.hpp"
#include "ss_testing/fields_contract.hpp"
#if SS_APP_HAS_MESH
#include "ss/mesh/load_fields.hpp"
#include "ss/render/camera_fields.hpp"
#endif
#if SS_APP_HAS_ANALOGY
#include "ss/analogy/options.hpp"
#endif

namespace {

using namespace ss::testing::analogy_render;
using ss::testing::TempDir;
namespace sf = ss::fields;

// A value as the command line takes it: numbers in their shortest exact form, booleans on|off.
std::string text_of(const sf::Value& v) {
  if (const auto* d = std::get_if<double>(&v)) {
    char buf[64];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, *d).ptr);
  }
  static constexpr std::string_view kOnOff[] = {"off", "on"};
  return sf::display(v, kOnOff, false);
}

// One flag per field given: the field's other value (or `chosen`), under the kebab-case flag or
// the snake_case name. Returns the values set, by field name.
template <class S>
std::map<std::string, sf::Value> flags_for(std::span<const sf::Field<S>> registry, std::string& args, bool snake,
                                           const std::map<std::string, sf::Value>& chosen,
                                           const std::vector<std::string>& skip = {}) {
  std::map<std::string, sf::Value> set;
  const S defaults{};
  for (const auto& f : registry) {
    const std::string name(f.name);
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    const auto it = chosen.find(name);
    const std::optional<sf::Value> v = it != chosen.end() ? it->second : ss::testing::other_value(f, f.get(defaults));
    if (!v) continue;
    std::string flag = f.flag_name();
    if (snake) std::replace(flag.begin(), flag.end(), '-', '_');
    args += " --" + flag + " " + text_of(*v);
    set[name] = *v;
  }
  return set;
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

template <class S>
void expect_recorded(std::span<const sf::Field<S>> registry, const std::map<std::string, sf::Value>& set,
                     const nlohmann::json& where, const std::string& label) {
  for (const auto& f : registry) {
    const auto it = set.find(std::string(f.name));
    if (it == set.end()) continue;
    const nlohmann::json want = sf::to_json(it->second, f.kind == sf::Kind::Bool ? f.choices : std::span<const std::string_view>{});
    ASSERT_TRUE(where.contains(std::string(f.name))) << label << ": " << f.name << " not in " << where.dump();
    EXPECT_EQ(where[std::string(f.name)], want) << label << ": " << f.name;
  }
}

// Every synthesis field, kebab-case and snake_case, reaches the run: --stats records each value.
TEST(AnalogyRenderFlags, EverySynthFieldIsAFlagUnderBothSpellings) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string base = "--style " + in.atlas + " --normals " + in.normals + " --mask " + in.mask;
  const auto fields = ss::synth::option_fields();
  // Coherent: every field the coherent sweep takes; then the paper's search for the names it refuses.
  const std::map<std::string, sf::Value> coherent_values{{"passes", std::int64_t{2}}, {"threads", std::int64_t{2}}};
  const std::map<std::string, sf::Value> paper_values{{"search", std::string_view("targeted")},
                                                      {"init", std::string_view("noise")},
                                                      {"feature", std::string_view("rgb")},
                                                      {"order", std::string_view("random")}};
  std::vector<std::string> coherent_only, search_group, temporal_only;
  for (const auto& f : fields) {
    if (f.group == ss::synth::kTemporalGroup) temporal_only.emplace_back(f.name);  // a sequence's (sequence_test.cpp)
    else (f.group == ss::synth::kCoherentGroup ? coherent_only : search_group).emplace_back(f.name);
  }
  std::vector<std::string> still_skip{"init", "search", "feature", "order"}, paper_skip = coherent_only;
  still_skip.insert(still_skip.end(), temporal_only.begin(), temporal_only.end());
  paper_skip.insert(paper_skip.end(), temporal_only.begin(), temporal_only.end());
  std::map<std::string, std::string> stats_text;
  for (const bool snake : {false, true}) {
    SCOPED_TRACE(snake ? "snake_case" : "kebab-case");
    std::string args;
    const auto set = flags_for(fields, args, snake, coherent_values, still_skip);
    const std::string stats = dir.file(std::string("c") + (snake ? "s" : "k") + ".json");
    const Outcome r = run(dir, base + args + " --out " + dir.file("c.png") + " --stats " + stats);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
    const nlohmann::json j = read_json(stats);
    std::map<std::string, sf::Value> coherent, top = set;
    for (const auto& n : coherent_only) {
      coherent[n] = set.at(n);
      top.erase(n);
    }
    expect_recorded(fields, coherent, j["parameters"]["coherent"], "coherent");
    top.erase("seed");
    expect_recorded(fields, top, j["parameters"], "parameters");
    EXPECT_EQ(j["seed"], std::get<std::uint64_t>(set.at("seed")));
    EXPECT_EQ(set.size(), fields.size() - 4 - temporal_only.size());
    stats_text[snake ? "c_snake" : "c_kebab"] = j["parameters"].dump();

    std::string paper_args;
    const auto paper = flags_for(fields, paper_args, snake, paper_values, paper_skip);
    const std::string pstats = dir.file(std::string("p") + (snake ? "s" : "k") + ".json");
    const Outcome p = run(dir, base + paper_args + " --out " + dir.file("p.png") + " --stats " + pstats);
    ASSERT_EQ(p.code, 0) << paper_args << "\n" << p.err;
    std::map<std::string, sf::Value> ptop = paper;
    ptop.erase("seed");
    expect_recorded(fields, ptop, read_json(pstats)["parameters"], "paper");
  }
  EXPECT_EQ(stats_text["c_snake"], stats_text["c_kebab"]);  // both spellings, the same run
}

#if SS_APP_HAS_MESH
// The camera's and the mesh loader's fields: --stats records them (camera, mesh), under both spellings.
TEST(AnalogyRenderFlags, EveryCameraAndMeshFieldIsAFlagUnderBothSpellings) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string obj = dir.write("ball.obj", icosphere_obj());
  const std::map<std::string, sf::Value> small{{"width", std::int64_t{72}}, {"height", std::int64_t{54}}};
  for (const bool snake : {false, true}) {
    SCOPED_TRACE(snake ? "snake_case" : "kebab-case");
    std::string args;
    const auto camera = flags_for(ss::render::camera_fields(), args, snake, small);
    const auto load = flags_for(ss::mesh::load_fields(), args, snake, {});
    EXPECT_EQ(camera.size() + load.size(), ss::render::camera_fields().size() + ss::mesh::load_fields().size());
    const std::string stats = dir.file("m.json");
    const Outcome r = run(dir, "--style " + in.atlas + " --mesh " + obj + args + " --out " + dir.file("m.png") + " --stats " + stats);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
    const nlohmann::json j = read_json(stats);
    std::map<std::string, sf::Value> view = camera, framing;
    framing["fill"] = view.at("fill");
    view.erase("fill");
    expect_recorded(ss::render::camera_fields(), view, j["parameters"]["camera"], "camera");
    expect_recorded(ss::render::camera_fields(), framing, j["mesh"], "mesh");
    expect_recorded(ss::mesh::load_fields(), load, j["mesh"], "mesh");
    EXPECT_EQ(j["pixels"]["width"], 72);
  }
}
#endif

#if SS_APP_HAS_ANALOGY
TEST(AnalogyRenderFlags, EveryAnalogyFieldIsAFlagUnderBothSpellings) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string base = "--style " + in.atlas + " --normals " + in.normals + " --mask " + in.mask +
                           " --search full-flann --quiet";
  for (const bool snake : {false, true}) {
    SCOPED_TRACE(snake ? "snake_case" : "kebab-case");
    std::string args;
    const auto set = flags_for(ss::analogy::option_fields(), args, snake, {{"levels", std::int64_t{2}}});
    EXPECT_EQ(set.size(), ss::analogy::option_fields().size());
    const Outcome r = run(dir, base + args + " --out " + dir.file("a.png") + " --stats " + dir.file("a.json"));
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
    expect_recorded(ss::analogy::option_fields(), set, read_json(dir.file("a.json"))["parameters"]["analogy"], "analogy");
  }
}
#endif

std::string stdout_of(const TempDir& dir, const std::string& args, int* code) {
  const std::string out = dir.file("stdout.txt");
  const int status = std::system((std::string(ANALOGY_RENDER) + " " + args + " >" + out + " 2>/dev/null").c_str());
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return slurp(out);
}

TEST(AnalogyRenderFlags, HelpIsGroupedWithTwoExamplesAndVersionIsTheProjects) {
  TempDir dir;
  int code = -1;
  const std::string help = stdout_of(dir, "--help", &code);
  EXPECT_EQ(code, 0);
  std::size_t at = 0;
  for (const char* group : {"\nInput:", "\nMesh", "\nCamera", "\nStyle and search:", "\nCoherent-mode tuning",
                            "\nOutput:", "\nExamples:"}) {
    const std::size_t next = help.find(group, at);
    EXPECT_NE(next, std::string::npos) << group << " missing or out of order";
    if (next != std::string::npos) at = next;
  }
  const std::string examples = help.substr(help.find("\nExamples:\n") + 11);
  EXPECT_EQ(examples.substr(0, examples.find("\n\n")).find("analogy_render", 0), 2u);
  EXPECT_EQ(std::count(examples.begin(), examples.begin() + examples.find("\n\n"), '\n'), 1) << "two examples";
  EXPECT_NE(help.find("Exit codes: 0 ok, 1 other failure, 2 bad or contradicting flags, 3 bad input file, 4 nothing found"),
            std::string::npos);
  EXPECT_EQ(stdout_of(dir, "--version", &code), std::string("analogy_render ") + SS_PROJECT_VERSION + " (stylespheres)\n");
  EXPECT_EQ(code, 0);
  EXPECT_EQ(stdout_of(dir, "--style x.json --bogus --version", &code).rfind("analogy_render ", 0), 0u);
}

TEST(AnalogyRenderFlags, AMisspeltFlagNamesTheNearestAndAValueItsType) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  const std::string base = "--style " + in.atlas + " --normals " + in.normals + " --out " + dir.file("x.png");
  const std::pair<std::string, std::string> cases[] = {
      {" --widht 400", "unknown flag --widht: did you mean --width? (see --help)"},
      {" --tone-wieght 1", "unknown flag --tone-wieght: did you mean --tone-weight? (see --help)"},
      {" --tone_wieght 1", "unknown flag --tone_wieght: did you mean --tone-weight? (see --help)"},
      {" --stast s.json", "unknown flag --stast: did you mean --stats? (see --help)"},
      {" --xyzzy", "unknown flag --xyzzy (see --help)"},
      {" --width abc", "--width = 'abc': expected an integer"},
      {" --width 3.5", "--width = '3.5': expected an integer"},
      {" --sigma 1x", "--sigma = '1x': expected a finite number"},
      {" --seed -1", "--seed = '-1': expected a whole number, 0 or more"},
      {" --silhouette maybe", "--silhouette = 'maybe': expected on or off"},
      {" --search flann", "--search = 'flann': expected one of targeted | envmap | full-flann | full-exact | coherent"},
      {" --window 4", "--window = 4: expected an odd number from 1 to 31"},
      {" --azimuth 0,x", "--azimuth = 'x': expected a finite number"},
      {" --elevation 0,100", "--elevation = 100: expected degrees from -90 to 90"},
      {" 400", "unexpected argument 400 (see --help)"},
  };
  for (const auto& [extra, says] : cases) {
    const Outcome r = run(dir, base + extra);
    EXPECT_EQ(r.code, 2) << extra;
    EXPECT_EQ(r.err, "analogy_render: " + says + "\n") << extra;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

// Outputs are checked before any work, the message naming the flag with its dashes.
TEST(AnalogyRenderFlags, OutputsAreCheckedBeforeAnyWork) {
  TempDir dir;
  const Inputs in = make_inputs(dir);
  // A style that does not exist: reaching it would be exit 3; the outputs are refused first (2).
  const std::string base = "--style " + dir.file("missing.json") + " --normals " + in.normals;
  const std::pair<std::string, std::string> cases[] = {
      {" --out " + dir.file("no/x.png"), "--out '" + dir.file("no/x.png") + "': folder '" + dir.file("no") + "' does not exist"},
      {" --out " + dir.file("x.png") + " --stats " + dir.file("no/s.json"), "--stats '"},
      {" --out " + dir.file("x.png") + " --dump " + dir.file("no/d"), "--dump '"},
      {" --out " + dir.file("x.png") + " --manifest " + dir.file("m.txt"), "--manifest '"},
      {" --out " + dir.file("x.tiff"), "extension '.tiff'"},
      {" --out " + in.normals, "--out '" + in.normals + "': names the file --normals reads"},
      {" --out " + dir.file("x.png") + " --stats " + dir.file("x.png"), "names a file --out also writes"},
      {" --out " + dir.file("x.png") + " --dump " + dir.path().string(), "--dump '"},
  };
  for (const auto& [extra, says] : cases) {
    const Outcome r = run(dir, base + extra);
    EXPECT_EQ(r.code, 2) << extra << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.tiff")));
}

}  // namespace
