// SPDX-License-Identifier: BSD-3-Clause
// The output layer of every command: checked writes (a full disk is simulated without privileges
// by a file-size limit, RLIMIT_FSIZE, with SIGXFSZ ignored so that write(2) returns EFBIG), staged
// files and trees renamed into place, and the lock that refuses a second writer.
#include "vkvio/io/output_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/checked_file.hpp"
#include "vkvio/io/file_size_limit.hpp"
#include "vkvio/io/io_test_fixtures.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::io {
namespace {

namespace fs = std::filesystem;
using test_fixtures::error_text;
using test_fixtures::text_contains;

using test::read_text;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vkvio_output_folder_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OutputFolderTest, AFullDiskIsAnErrorNamingTheFileNotACutFile) {
  const fs::path path = dir_ / "big.txt";
  const std::string text(20000, 'x');
  std::string message;
  {
    const FileSizeLimit limit(4096);
    message = error_text([&] { write_file_checked(path, text); });
  }
  EXPECT_TRUE(text_contains(message, path.string() + ": write failed")) << message;
  EXPECT_TRUE(text_contains(message, "file-size limit")) << message;
}

TEST_F(OutputFolderTest, ATrajectoryCutByAFullDiskIsAnError) {
  std::string message;
  std::vector<StampedPose> poses(80);
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i].t_ns = 1'000'000'000'000 + static_cast<int64_t>(i);
  {
    const FileSizeLimit limit(1024);
    message = error_text([&] { write_trajectory(dir_ / "trajectory.txt", poses, TrajectoryFormat::Tum); });
  }
  EXPECT_TRUE(text_contains(message, (dir_ / "trajectory.txt").string())) << message;
}

TEST_F(OutputFolderTest, StagedFilesAppearOnlyWhenCommittedAndVanishOtherwise) {
  {
    OutputFolder out(dir_ / "out", "vkvio test");
    write_file_checked(out.stage("a.txt"), "a");
    write_file_checked(out.stage("sub/b.txt"), "b");
    EXPECT_FALSE(fs::exists(dir_ / "out" / "a.txt"));
    EXPECT_TRUE(fs::exists(dir_ / "out" / ".a.txt.tmp"));
    // Not committed (an error on the way): nothing under the final names, no temporary left.
  }
  EXPECT_FALSE(fs::exists(dir_ / "out" / "a.txt"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".a.txt.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "sub" / ".b.txt.tmp"));
  {
    OutputFolder out(dir_ / "out", "vkvio test");
    write_file_checked(out.stage("a.txt"), "a");
    write_file_checked(out.stage("sub/b.txt"), "b");
    out.commit();
  }
  EXPECT_EQ(read_text(dir_ / "out" / "a.txt"), "a");
  EXPECT_EQ(read_text(dir_ / "out" / "sub" / "b.txt"), "b");
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "out")) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left behind: " << entry.path();
  }
}

TEST_F(OutputFolderTest, AStagedTreeReplacesAnOlderOneWholeWithTheSummaryLast) {
  fs::create_directories(dir_ / "out" / "mav0" / "old_only");
  {
    OutputFolder out(dir_ / "out", "vkvio test");
    const fs::path tree = out.stage_tree();
    fs::create_directories(tree / "mav0" / "cam0");
    write_file_checked(tree / "mav0" / "cam0" / "data.csv", "new");
    write_file_checked(tree / "sequence.json", "{}");
    EXPECT_TRUE(fs::exists(dir_ / "out" / "mav0" / "old_only"));  // the old one stays until commit
    out.commit({"sequence.json"});
  }
  EXPECT_FALSE(fs::exists(dir_ / "out" / "mav0" / "old_only"));
  EXPECT_EQ(read_text(dir_ / "out" / "mav0" / "cam0" / "data.csv"), "new");
  EXPECT_TRUE(fs::exists(dir_ / "out" / "sequence.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".vkvio-staging.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".mav0.old.tmp"));
}

TEST_F(OutputFolderTest, AFullDiskInAStagedTreeLeavesNothingBehind) {
  {
    OutputFolder out(dir_ / "out", "vkvio test");
    const fs::path tree = out.stage_tree();
    const FileSizeLimit limit(2048);
    EXPECT_THROW(write_file_checked(tree / "big.bin", std::string(10000, 'x')), Error);
  }
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

TEST_F(OutputFolderTest, ASecondWriterIsRefusedNamingTheFirstsPid) {
  const OutputFolder first(dir_ / "out", "vkvio run");
  const std::string message = error_text([&] { const OutputFolder second(dir_ / "out", "vkvio run"); });
  EXPECT_TRUE(text_contains(message, (dir_ / "out").string() + ": another vkvio is writing into this folder (PID " +
                                         std::to_string(getpid()) + ", vkvio run)"))
      << message;
}

TEST_F(OutputFolderTest, TheLockEndsWithItsWriter) {
  { const OutputFolder first(dir_ / "out", "vkvio run"); }
  const OutputFolder again(dir_ / "out", "vkvio run");
  EXPECT_TRUE(fs::exists(dir_ / "out" / ".vkvio.lock"));
}

TEST_F(OutputFolderTest, TemporariesOfAKilledWriterAreRemovedAndNamedByTheirHiddenPaths) {
  fs::create_directories(dir_ / "out" / ".vkvio-staging.tmp" / "mav0");
  std::ofstream(dir_ / "out" / ".summary.json.tmp") << "{";
  std::ofstream(dir_ / "out" / ".notes.txt.tmp") << "not ours";
  OutputFolder out(dir_ / "out", "vkvio run");
  const std::vector<fs::path> removed = out.remove_stale_temporaries({"summary.json", "trajectory.txt"});
  ASSERT_EQ(removed.size(), 2u);
  EXPECT_EQ(removed[0], dir_ / "out" / ".vkvio-staging.tmp");
  EXPECT_EQ(removed[1], dir_ / "out" / ".summary.json.tmp");
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".summary.json.tmp"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / ".notes.txt.tmp"));  // not a name of this command: kept
}

TEST_F(OutputFolderTest, AFileWhereTheFolderShouldBeIsAnError) {
  std::ofstream(dir_ / "file") << "x";
  EXPECT_TRUE(text_contains(error_text([&] { const OutputFolder out(dir_ / "file", "vkvio run"); }), "not a folder"));
}

}  // namespace
}  // namespace vkvio::io
