// SPDX-License-Identifier: BSD-3-Clause
// The run directory: made ready before any work, never mixed with an older run, written under
// temporary names, trajectory segments marked so that readers still read the files.
#include "vkvio/pipeline/run_output.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "synthetic_recording.hpp"
#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/eval/run_files.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::pipeline {
namespace {

namespace fs = std::filesystem;

using test::error_of;
using test::read_text;

class RunOutput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RunOutput, AFolderWithAnOlderRunIsRefusedUnlessOverwrite) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "{}";
  std::ofstream(out / "trajectory.txt") << "# old\n";
  std::ofstream(out / "notes.md") << "mine";
  const std::string message = error_of([&] { (void)prepare_run_directory(out, false); });
  EXPECT_NE(message.find("holds the files of another run (trajectory.txt, summary.json)"), std::string::npos)
      << message;
  EXPECT_NE(message.find("--overwrite"), std::string::npos) << message;
  EXPECT_TRUE(fs::exists(out / "summary.json"));

  (void)prepare_run_directory(out, true);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "trajectory.txt"));
  EXPECT_TRUE(fs::exists(out / "notes.md"));  // not a run file: kept
  EXPECT_FALSE(fs::exists(out / ".vkvio_write_probe"));
}

TEST_F(RunOutput, AFolderWithOnlyOtherFilesOrNothingIsFine) {
  const fs::path out = dir_ / "a" / "b";
  (void)prepare_run_directory(out, false);  // created
  EXPECT_TRUE(fs::is_directory(out));
  std::ofstream(out / "notes.md") << "mine";
  (void)prepare_run_directory(out, false);
}

TEST_F(RunOutput, TemporariesOfARunKilledWhileWritingAreRemovedNamingTheirHiddenPaths) {
  // What a SIGKILL between staging and renaming leaves: on 9cb03b6 the folder was refused as
  // holding "summary.json", a file ls does not show (only .summary.json.tmp is there).
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / ".summary.json.tmp") << "{";
  std::ofstream(out / ".trajectory.txt.tmp") << "# half";
  const io::OutputFolder folder = prepare_run_directory(out, false);
  ASSERT_EQ(folder.warnings().size(), 2u);
  EXPECT_NE(folder.warnings()[0].find((out / ".trajectory.txt.tmp").string() + ": removed a temporary left by a vkvio"),
            std::string::npos)
      << folder.warnings()[0];
  EXPECT_NE(folder.warnings()[1].find(".summary.json.tmp"), std::string::npos) << folder.warnings()[1];
  EXPECT_FALSE(fs::exists(out / ".summary.json.tmp"));
  EXPECT_FALSE(fs::exists(out / ".trajectory.txt.tmp"));
}

TEST_F(RunOutput, ASecondRunIntoTheSameFolderIsRefusedWhileTheFirstWrites) {
  // On 9cb03b6 both passed the "holds another run" check and mixed their files.
  const fs::path out = dir_ / "out";
  const io::OutputFolder first = prepare_run_directory(out, false);
  const std::string message = error_of([&] { (void)prepare_run_directory(out, true); });
  EXPECT_NE(message.find("another vkvio is writing into this folder (PID " + std::to_string(getpid()) + ", vkvio run)"),
            std::string::npos)
      << message;
}

TEST_F(RunOutput, AnUnwritableFolderFailsBeforeAnyWork) {
  // /proc/self exists and is a folder, but nothing can be created in it (even as root).
  const std::string message = error_of([] { (void)prepare_run_directory("/proc/self", false); });
  EXPECT_NE(message.find("/proc/self: the output folder is not writable"), std::string::npos) << message;
  std::ofstream(dir_ / "file") << "x";
  EXPECT_NE(error_of([&] { (void)prepare_run_directory(dir_ / "file", false); }).find("not a folder"),
            std::string::npos);
}

TEST_F(RunOutput, TheDirectoryIsWrittenWholeWithSegmentsMarkedAndNoTemporaryFilesLeft) {
  const fs::path root = dir_ / "recording";
  test::write_synthetic_recording(root, {.num_frames = 6});
  const auto dataset = io::open_dataset(root);
  const camera::Calibration calib = io::load_calibration(test::synthetic_recording_calibration());

  RunResult result;
  result.frontend_name = "cpu";
  result.interrupted = true;
  for (std::size_t i = 0; i < 6; ++i) {
    odometry::FrameResult r;
    r.frame_index = i;
    r.t_ns = dataset->frame_timestamps_ns()[i];
    r.tracked_points = {50, 40};
    r.num_landmarks = i == 2 ? 0 : 60;
    r.health = i == 2 ? odometry::FrameHealth::Lost : odometry::FrameHealth::Ok;
    if (i == 2) r.health_reason = "no landmarks";
    r.segment = i < 3 ? 0 : 1;  // the estimator was re-initialised after frame 2
    if (i != 3) {               // frame 3 initialises the new estimator
      r.pose = backend::PoseEstimate{};
      r.pose->T_world_imu.translation() = Eigen::Vector3d(0.1 * static_cast<double>(i), 0, 0);
    } else {
      r.health = odometry::FrameHealth::NotInitialised;
    }
    result.frames.push_back(r);
  }
  result.health = summarize_health(result.frames, 1.0);
  const fs::path out = dir_ / "out";
  io::OutputFolder folder = prepare_run_directory(out, false);
  RunDescription description;
  description.dataset_name = "synthetic";
  const eval::RunSummary summary = write_run_directory(folder, result, *dataset, calib, description);

  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << "temporary file left: " << entry.path();
  }
  for (const std::string name : {"trajectory.txt", "trajectory.csv", "frames.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  const std::string tum = read_text(out / "trajectory.txt");
  const auto mark = tum.find("# segment 1 from t_ns ");
  ASSERT_NE(mark, std::string::npos) << tum;
  // The mark stands right before the first pose of segment 1 (frame 4), after frame 2's.
  const std::string frame4_s = fmt::format("{}.", dataset->frame_timestamps_ns()[4] / 1'000'000'000);
  EXPECT_LT(mark, tum.rfind(frame4_s));
  EXPECT_NE(read_text(out / "trajectory.csv").find("# segment 1"), std::string::npos);
  // Readers skip the mark: every pose is there, in both formats.
  EXPECT_EQ(io::read_trajectory(out / "trajectory.txt").poses.size(), 5u);
  EXPECT_EQ(io::read_trajectory(out / "trajectory.csv").poses.size(), 5u);

  const eval::RunSummary read = eval::read_run_summary(out / "summary.json");
  EXPECT_TRUE(read.extra["interrupted"].get<bool>());
  EXPECT_EQ(read.extra["health"]["frames"]["lost"].get<int>(), 1);
  EXPECT_EQ(read.extra["health"]["reasons"]["lost"]["no landmarks"].get<int>(), 1);
  EXPECT_EQ(read.extra["health"]["segments"].get<int>(), 2);
  EXPECT_EQ(read.extra["dropped_frames"]["no_imu"].get<int>(), 0);
  EXPECT_EQ(summary.dataset, "synthetic");
  const auto frames = eval::read_frames_csv(out / "frames.csv");
  ASSERT_EQ(frames.size(), 6u);
  EXPECT_EQ(frames[2].state, "lost");
  EXPECT_EQ(frames[3].state, "not_initialised");
}

TEST_F(RunOutput, AtomicTextWriteReplacesTheFileWhole) {
  write_text_file_atomically(dir_ / "a.txt", "first");
  write_text_file_atomically(dir_ / "a.txt", "second");
  EXPECT_EQ(read_text(dir_ / "a.txt"), "second");
  EXPECT_FALSE(fs::exists(dir_ / ".a.txt.tmp"));
  EXPECT_THROW(write_text_file_atomically("/proc/self/nope/a.txt", "x"), Error);
}

TEST(DatasetName, TheSequenceFolderNotMav0) {
  EXPECT_EQ(dataset_name_of("/data/V1_01_easy/mav0"), "V1_01_easy");
  EXPECT_EQ(dataset_name_of("/data/V1_01_easy/"), "V1_01_easy");
}

}  // namespace
}  // namespace vkvio::pipeline
