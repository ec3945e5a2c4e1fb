#include "ss/core/file_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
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

TEST(FileIo, PendingFileIsRenamedWholeOnCommit) {
  testing::TempDir dir;
  const std::string out = dir.file("clip.mp4");
  {
    PendingFile pending(out, ".mp4");
    EXPECT_EQ(pending.path(), out);
    const std::string tmp = pending.temporary();
    EXPECT_EQ(std::filesystem::path(tmp).parent_path(), dir.path());
    EXPECT_EQ(std::filesystem::path(tmp).extension(), ".mp4");  // the writer picks its format by it
    EXPECT_TRUE(std::filesystem::exists(tmp));
    EXPECT_EQ(testing::count_temporaries(dir.path()), 1);
    std::ofstream(tmp, std::ios::binary) << "frames";
    EXPECT_FALSE(std::filesystem::exists(out));  // nothing under the output's name until the end
    pending.commit();
    EXPECT_TRUE(pending.committed());
  }
  const auto bytes = read_file(out, "video");
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), "frames");
  EXPECT_EQ(testing::count_temporaries(dir.path()), 0);
}

TEST(FileIo, PendingFileNotCommittedLeavesNothing) {
  testing::TempDir dir;
  {
    PendingFile pending(dir.file("clip.mp4"), ".mp4");
    std::ofstream(pending.temporary(), std::ios::binary) << "half a video";
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("clip.mp4")));
  EXPECT_EQ(testing::count_temporaries(dir.path()), 0);
  EXPECT_THROW(PendingFile(dir.file("nope/clip.mp4")), std::runtime_error);
}

TEST(FileIo, PendingFileIsRemovedByTheSignalHandlersSweep) {
  testing::TempDir dir;
  PendingFile pending(dir.file("clip.mp4"), ".mp4");
  std::ofstream(pending.temporary(), std::ios::binary) << "half a video";
  remove_pending_temporaries_from_signal_handler();  // what the apps' SIGINT handler calls
  EXPECT_EQ(testing::count_temporaries(dir.path()), 0);
  try {
    pending.commit();
    ADD_FAILURE() << "committed a removed temporary";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("clip.mp4"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("clip.mp4")));
}

}  // namespace
}  // namespace ss
