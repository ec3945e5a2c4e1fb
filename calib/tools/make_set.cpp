// calib_make_set OUT_DIR [FIRST] [COUNT]: writes synthetic cases (calib/sets/synthetic.hpp) as
// PNG files plus truth.json, to look at them or to feed sphere_calibrate by hand.
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "ss/core/core.hpp"
#include "synthetic.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: calib_make_set OUT_DIR [FIRST=0] [COUNT=8]\n");
    return 2;
  }
  try {
    const std::filesystem::path dir(argv[1]);
    const int first = argc > 2 ? std::stoi(argv[2]) : 0, count = argc > 3 ? std::stoi(argv[3]) : 8;
    std::filesystem::create_directories(dir);
    nlohmann::json truth = nlohmann::json::object();
    for (int s = first; s < first + count; ++s) {
      const auto c = ss::calib::sets::make_case(static_cast<std::uint64_t>(s));
      const std::string name = "case_" + std::to_string(s) + ".png";
      ss::write_image((dir / name).string(), c.rgb);
      truth[name] = {{"ellipse", c.truth.to_json()}, {"describe", c.describe()}};
    }
    ss::write_file_atomic((dir / "truth.json").string(), truth.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calib_make_set: %s\n", e.what());
    return 1;
  }
  return 0;
}
