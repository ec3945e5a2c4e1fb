// Replays saved fuzzer inputs through a target's LLVMFuzzerTestOneInput without libFuzzer, so the
// regressions run in every build. Arguments: folders (or files) of inputs. Fails (exit 1) when no
// non-empty input was replayed: a missing or emptied folder must not pass as a green replay.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int ran = 0, non_empty = 0;
  for (int i = 1; i < argc; ++i) {
    std::vector<fs::path> files;
    if (fs::is_directory(argv[i])) {
      for (const auto& e : fs::directory_iterator(argv[i])) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
    } else if (fs::is_regular_file(argv[i])) {
      files.push_back(argv[i]);
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++ran;
      non_empty += !bytes.empty();
    }
  }
  std::printf("replayed %d inputs, %d non-empty\n", ran, non_empty);
  if (non_empty == 0) {
    std::fprintf(stderr, "replay: no non-empty input to replay\n");
    return 1;
  }
  return 0;
}
