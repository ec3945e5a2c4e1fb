#include "ss/core/data_paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ss/core/check.hpp"
#include "ss_testing/temp_dir.hpp"

namespace fs = std::filesystem;

namespace ss {
namespace {

// Sets SS_DATA_DIR for one test and restores what was there.
class DataDirOverride {
 public:
  explicit DataDirOverride(const std::string& value) {
    if (const char* old = std::getenv(kDataDirVariable)) old_ = old;
    ::setenv(kDataDirVariable, value.c_str(), 1);
  }
  ~DataDirOverride() {
    if (old_) ::setenv(kDataDirVariable, old_->c_str(), 1);
    else ::unsetenv(kDataDirVariable);
  }

 private:
  std::optional<std::string> old_;
};

TEST(DataPaths, FoundAboveTheExecutableAsAnInstallLaysItOut) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "prefix/bin");
  fs::create_directories(dir.path() / "prefix/share/stylespheres/styles");
  const auto found = data_dir_above(dir.path() / "prefix/bin/analogy_render");
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(fs::equivalent(*found, dir.path() / "prefix/share/stylespheres"));
  // The nearest wins: a tree nested deeper finds its own.
  fs::create_directories(dir.path() / "prefix/opt/share/stylespheres");
  fs::create_directories(dir.path() / "prefix/opt/bin");
  EXPECT_TRUE(fs::equivalent(*data_dir_above(dir.path() / "prefix/opt/bin/app"),
                             dir.path() / "prefix/opt/share/stylespheres"));
}

TEST(DataPaths, NothingAboveAnExecutableOutsideAnyTree) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "bin");
  fs::create_directories(dir.path() / "bin/share/other");
  EXPECT_FALSE(data_dir_above(dir.path() / "bin/app").has_value());
}

TEST(DataPaths, TheBuildTreeFindsTheSourceData) {
  ::unsetenv(kDataDirVariable);
  const auto found = bundled_data_dir();  // this test program lives in the build tree
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(fs::equivalent(*found, fs::path(SS_SOURCE_DIR) / "data"));
  const auto names = bundled_style_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "pencil_hatching"), names.end());
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  const auto atlas = find_bundled_style("pencil_hatching");
  ASSERT_TRUE(atlas.has_value());
  EXPECT_TRUE(fs::equivalent(*atlas, fs::path(SS_SOURCE_DIR) / "data/styles/pencil_hatching.json"));
}

TEST(DataPaths, OverrideNamesTheFolder) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "styles");
  dir.write("styles/b_style.json", "{}");
  dir.write("styles/a-style.json", "{}");
  dir.write("styles/a-style.png", "");
  DataDirOverride env(dir.path().string());
  EXPECT_EQ(*bundled_data_dir(), dir.path());
  EXPECT_EQ(bundled_style_names(), (std::vector<std::string>{"a-style", "b_style"}));
  EXPECT_EQ(*find_bundled_style("b_style"), dir.path() / "styles/b_style.json");
}

TEST(DataPaths, PathsAndExistingFilesAreLeftToTheirLoader) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "styles");
  dir.write("styles/x.json", "{}");
  DataDirOverride env(dir.path().string());
  EXPECT_FALSE(find_bundled_style("missing/x").has_value());
  EXPECT_FALSE(find_bundled_style("x.json").has_value());
  EXPECT_FALSE(find_bundled_style("").has_value());
  // A file of that name in the working folder is the file, not the bundled style.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  dir.write("x", "not an atlas");
  const auto here = find_bundled_style("x");
  fs::current_path(cwd);
  EXPECT_FALSE(here.has_value());
}

TEST(DataPaths, RefusalsNameTheInput) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "styles");
  dir.write("styles/only_one.json", "{}");
  {
    DataDirOverride env(dir.path().string());
    try {
      find_bundled_style("pencil_hatchin");
      FAIL() << "no error for an unknown style";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("style 'pencil_hatchin'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bundled: only_one"), std::string::npos) << e.what();
    }
  }
  DataDirOverride env(dir.file("not_a_folder"));
  try {
    bundled_data_dir();
    FAIL() << "no error for an override that is not a folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("SS_DATA_DIR '" + dir.file("not_a_folder") + "': not a folder"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ss
