// SPDX-License-Identifier: BSD-3-Clause
// The real `vkvio run` as a child process on a recording the test writes (no ../shared needed):
// SIGINT/SIGTERM stop it cleanly with the frames so far written and marked interrupted; an output
// folder holding another run, or one that cannot be written, is refused before any frame.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "synthetic_recording.hpp"
#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

using test::read_text;

fs::path work_dir(const std::string& name) {
  return test::make_fresh_dir(fs::path(VKVIO_TEST_WORK_DIR) / "signals" / name);
}

/// `vkvio run` started in the background, its stdout and stderr in a file.
class Child : public test::ChildProcess {
 public:
  Child(const fs::path& dataset, const fs::path& out, const std::vector<std::string>& extra, const fs::path& logs,
        const std::string& log_name = "output.log")
      : ChildProcess(arguments(dataset, out, extra), logs / log_name) {}

 private:
  static std::vector<std::string> arguments(const fs::path& dataset, const fs::path& out,
                                            const std::vector<std::string>& extra) {
    std::vector<std::string> args{
        VKVIO_APP_PATH, "run",       dataset.string(), "--calib", test::synthetic_recording_calibration().string(),
        "--out",        out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
};

/// A 10 s recording played at its own rate: long enough to be interrupted in the middle.
fs::path long_recording(const fs::path& dir) {
  test::SyntheticRecordingSpec spec;
  spec.num_frames = 200;
  test::write_synthetic_recording(dir / "recording", spec);
  return dir / "recording";
}

void expect_interrupted_run(int signal_number, int expected_exit) {
  const fs::path dir = work_dir(fmt::format("signal_{}", signal_number));
  const fs::path out = dir / "out";
  Child child(long_recording(dir), out, {"--realtime", "1"}, dir);
  ASSERT_TRUE(child.started());
  // The first progress line comes after a second of running.
  ASSERT_TRUE(child.wait_for_output("progress [")) << child.output();
  child.signal(signal_number);
  const int exit_code = child.wait_exit();
  const std::string output = child.output();
  ASSERT_EQ(exit_code, expected_exit) << output;
  EXPECT_NE(output.find("interrupted by signal"), std::string::npos) << output;

  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_TRUE(summary["extra"]["interrupted"].get<bool>());
  const auto pushed = summary["extra"]["frames_pushed"].get<std::size_t>();
  EXPECT_GT(pushed, 0u);
  EXPECT_LT(pushed, 200u);
  EXPECT_EQ(summary["extra"]["frames_expected"].get<std::size_t>(), 200u);
  // The trajectory so far is complete and readable; no temporary file is left.
  const io::Trajectory trajectory = io::read_trajectory(out / "trajectory.txt");
  EXPECT_GT(trajectory.poses.size(), 0u);
  EXPECT_EQ(trajectory.poses.size(), summary["extra"]["poses"].get<std::size_t>());
  for (const auto& entry : fs::directory_iterator(out)) EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

TEST(Signals, SigintWritesTheRunSoFarMarkedInterruptedAndExits130) { expect_interrupted_run(SIGINT, 130); }

TEST(Signals, SigtermWritesTheRunSoFarMarkedInterruptedAndExits143) { expect_interrupted_run(SIGTERM, 143); }

// A closed terminal or ssh session: on 9cb03b6 SIGHUP killed the run with nothing written.
TEST(Signals, SighupWritesTheRunSoFarMarkedInterruptedAndExits129) { expect_interrupted_run(SIGHUP, 129); }

TEST(Outputs, ASecondRunIntoTheSameFolderIsRefusedNamingTheFirstsPid) {
  // On 9cb03b6 both runs passed the "holds another run" check and wrote into one folder.
  const fs::path dir = work_dir("two_writers");
  const fs::path out = dir / "out";
  Child first(long_recording(dir), out, {"--realtime", "1"}, dir, "first.log");
  ASSERT_TRUE(first.started());
  ASSERT_TRUE(first.wait_for_output("progress [")) << first.output();
  Child second(dir / "recording", out, {"--overwrite"}, dir, "second.log");
  ASSERT_TRUE(second.started());
  EXPECT_EQ(second.wait_exit(), 1) << second.output();
  EXPECT_NE(second.output().find(fmt::format("{}: another vkvio is writing into this folder (PID {}, vkvio run)",
                                             out.string(), first.pid())),
            std::string::npos)
      << second.output();
  first.signal(SIGINT);
  EXPECT_EQ(first.wait_exit(), 130) << first.output();
  EXPECT_TRUE(fs::exists(out / "summary.json"));  // the first run's, whole
}

TEST(Outputs, AnOutFolderHoldingAnotherRunIsRefusedUnlessOverwrite) {
  const fs::path dir = work_dir("older_run");
  test::SyntheticRecordingSpec spec;
  spec.num_frames = 5;
  test::write_synthetic_recording(dir / "recording", spec);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << R"({"dataset": "older", "frontend": "cpu"})";
  {
    Child child(dir / "recording", out, {"--allow-degraded"}, dir);
    ASSERT_TRUE(child.started());
    EXPECT_EQ(child.wait_exit(), 1) << child.output();
    EXPECT_NE(child.output().find("holds the files of another run (summary.json)"), std::string::npos)
        << child.output();
    EXPECT_NE(read_text(out / "summary.json").find("older"), std::string::npos);  // untouched
  }
  Child child(dir / "recording", out, {"--allow-degraded", "--overwrite"}, dir);
  ASSERT_TRUE(child.started());
  EXPECT_EQ(child.wait_exit(), 0) << child.output();
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["dataset"].get<std::string>(), "recording");
}

TEST(Outputs, AnUnwritableOutFolderFailsBeforeAnyFrame) {
  const fs::path dir = work_dir("unwritable");
  test::write_synthetic_recording(dir / "recording", {.num_frames = 5});
  Child child(dir / "recording", "/proc/self", {}, dir);
  ASSERT_TRUE(child.started());
  EXPECT_EQ(child.wait_exit(), 1) << child.output();
  const std::string output = child.output();
  EXPECT_NE(output.find("/proc/self: the output folder is not writable"), std::string::npos) << output;
  EXPECT_EQ(output.find("frames,"), std::string::npos) << "frames were processed first: " << output;
}

TEST(Outputs, ARunWithoutVisionExits2UnlessAllowDegraded) {
  // A FAST threshold above any contrast of the recording: no point in any frame, every pose
  // IMU-only. (An IMU wholly after the images, the other way to get there, is refused before the
  // first frame: InputFaults.AnImuWhollyAfterTheImagesIsAnError.)
  const fs::path dir = work_dir("no_vision");
  test::SyntheticRecordingSpec spec;
  spec.num_frames = 30;
  test::write_synthetic_recording(dir / "recording", spec);
  const fs::path blind_config = dir / "blind_config.json";
  std::ofstream(blind_config) << R"({"value0": {"config.optical_flow_detection_min_threshold": 255,
                                                 "config.optical_flow_detection_max_threshold": 255}})";
  {
    Child child(dir / "recording", dir / "out", {"--config", blind_config.string()}, dir);
    ASSERT_TRUE(child.started());
    EXPECT_EQ(child.wait_exit(), 2) << child.output();
    EXPECT_NE(child.output().find("error: vision contributed to no frame of 30"), std::string::npos) << child.output();
    const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "out" / "summary.json"));
    EXPECT_TRUE(summary["extra"]["health"]["vision_failed"].get<bool>());
  }
  Child child(dir / "recording", dir / "out", {"--config", blind_config.string(), "--overwrite", "--allow-degraded"},
              dir);
  ASSERT_TRUE(child.started());
  EXPECT_EQ(child.wait_exit(), 0) << child.output();
  EXPECT_NE(child.output().find("********"), std::string::npos) << child.output();
}

}  // namespace
}  // namespace vkvio
