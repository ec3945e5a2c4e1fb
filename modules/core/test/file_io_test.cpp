#include "ss/core/file_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "ss/core/check.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss {
namespace {

TEST(FileIo, AtomicWriteThenRead) {
  testing::TempDir dir;
  write_file_atomic(dir.file("a.txt"), std::string("hello"));
  const auto bytes = read_file(dir.file("a.txt"), "text");
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), "hello");
  EXPECT_EQ(testing::count_temporaries(dir.path()), 0);
}

TEST(FileIo, AtomicWriteReplacesWhole) {
  testing::TempDir dir;
  write_file_atomic(dir.file("a.txt"), std::string(10000, 'x'));
  write_file_atomic(dir.file("a.txt"), std::string("short"));
  const auto bytes = read_file(dir.file("a.txt"), "text");
  EXPECT_EQ(bytes.size(), 5u);
}

TEST(FileIo, WriteIntoMissingFolderFailsCleanly) {
  testing::TempDir dir;
  EXPECT_THROW(write_file_atomic(dir.file("nope/a.txt"), std::string("x")), std::runtime_error);
}

TEST(FileIo, ReadRefusals) {
  testing::TempDir dir;
  EXPECT_THROW(read_file(dir.file("missing"), "image"), InputError);
  EXPECT_THROW(read_file(dir.path().string(), "image"), InputError);
  EXPECT_THROW(read_file(dir.write("empty", ""), "image"), InputError);
  EXPECT_THROW(read_file(dir.write("big", std::string(100, 'x')), "image", 10), InputError);
}

}  // namespace
}  // namespace ss
