// calib_make_set OUT_DIR [FIRST] [COUNT] [--hard]: writes synthetic cases (calib/sets/synthetic.hpp,
// or with --hard the hard kinds of calib/sets/hard.hpp) as PNG files plus truth.json, to look at
// them or to feed sphere_calibrate by hand.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hard.hpp"
#include "ss/core/core.hpp"
#include "synthetic.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args;
  bool hard = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--hard") {
      hard = true;
    } else if (arg == "-h" || arg == "--help") {
      std::printf("usage: calib_make_set OUT_DIR [FIRST=0] [COUNT=8] [--hard]\n");
      return 0;
    } else if (arg.size() > 1 && arg[0] == '-' && !std::isdigit(static_cast<unsigned char>(arg[1]))) {
      std::fprintf(stderr, "calib_make_set: unknown flag '%s' (usage: calib_make_set OUT_DIR [FIRST=0] [COUNT=8] [--hard])\n", arg.c_str());
      return 2;
    } else {
      args.emplace_back(argv[i]);
    }
  }
  if (args.empty() || args.size() > 3) {
    std::fprintf(stderr, "usage: calib_make_set OUT_DIR [FIRST=0] [COUNT=8] [--hard]\n");
    return 2;
  }
  try {
    const std::filesystem::path dir(args[0]);
    const int first = args.size() > 1 ? std::stoi(args[1]) : 0, count = args.size() > 2 ? std::stoi(args[2]) : 8;
    std::filesystem::create_directories(dir);
    nlohmann::json truth = nlohmann::json::object();
    for (int s = first; s < first + count; ++s) {
      const auto seed = static_cast<std::uint64_t>(s);
      const auto c = hard ? ss::calib::sets::make_hard_case(seed) : ss::calib::sets::make_case(seed);
      const std::string name = (hard ? "hard_" : "case_") + std::to_string(s) + ".png";
      ss::write_image((dir / name).string(), c.rgb);
      nlohmann::json t = {{"ellipse", c.truth.to_json()}, {"describe", c.describe()}};
      if (!c.quad.empty()) {
        for (const auto& p : c.quad) t["quad"].push_back({p.x, p.y});
      }
      truth[name] = t;
    }
    ss::write_file_atomic((dir / "truth.json").string(), truth.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calib_make_set: %s\n", e.what());
    return 1;
  }
  return 0;
}
