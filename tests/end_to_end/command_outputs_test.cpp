// SPDX-License-Identifier: BSD-3-Clause
// Every command that writes, as careful as `vkvio run` (issue 24), tried as a child process:
//   - on a full disk (a file-size limit, `ulimit -f`, with SIGXFSZ ignored so that write(2)
//     fails with EFBIG as it fails with ENOSPC on a full disk): exit 1 with an error naming the
//     file, nothing half-written under a final name, no temporary left;
//   - stopped by SIGINT/SIGTERM/SIGHUP: the work so far written and marked, exit 128 + N;
//   - checks that fit the command (track needs no IMU; info tells run's verdict honestly);
//   - progress in place only on a terminal.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "run_command.hpp"
#include "synthetic_recording.hpp"
#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/io_test_fixtures.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

using test::contains;
using test::read_text;

fs::path work_dir(const std::string& name) {
  return test::make_fresh_dir(fs::path(VKVIO_TEST_WORK_DIR) / "command_outputs" / name);
}

std::string quoted(const fs::path& path) { return fmt::format("'{}'", path.string()); }
std::string app() { return quoted(VKVIO_APP_PATH); }
std::string calibration() { return quoted(test::synthetic_recording_calibration()); }

fs::path recording(const fs::path& dir, std::size_t frames) {
  test::SyntheticRecordingSpec spec;
  spec.num_frames = frames;
  test::write_synthetic_recording(dir / "recording", spec);
  return dir / "recording";
}

/// `vkvio ARGS` with every file it writes limited to `kib` KiB.
std::pair<int, std::string> run_with_file_size_limit(int kib, const std::string& args) {
  return test::run_capture(fmt::format("bash -c \"trap '' XFSZ; ulimit -f {}; exec {} {}\"", kib, app(), args));
}

/// Every path under `dir` whose name starts with '.' (a temporary, a lock) or is in `names`.
std::vector<std::string> leftovers(const fs::path& dir, const std::vector<std::string>& names) {
  std::vector<std::string> found;
  if (!fs::exists(dir)) return found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.' || std::find(names.begin(), names.end(), name) != names.end()) {
      found.push_back(entry.path().string());
    }
  }
  return found;
}

TEST(FullDisk, TrackFailsNamingTheFileAndLeavesNoCutFile) {
  // On 9cb03b6: exit 0 with keypoints.csv cut mid-line (its writes were never checked).
  const fs::path dir = work_dir("track");
  const fs::path data = recording(dir, 8);
  const auto [status, output] = run_with_file_size_limit(
      16, fmt::format("track {} --calib {} --out {}", quoted(data), calibration(), quoted(dir / "out")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(
      contains(output, (dir / "out" / "keypoints.csv").string() + " (staged as .keypoints.csv.tmp): write failed"))
      << output;
  EXPECT_TRUE(contains(output, "over the file-size limit")) << output;
  EXPECT_EQ(leftovers(dir / "out", {"keypoints.csv", "timing.csv", "summary.json"}), std::vector<std::string>{});
}

TEST(FullDisk, RunFailsNamingTheFileAndLeavesNoCutFile) {
  const fs::path dir = work_dir("run");
  const fs::path data = recording(dir, 20);
  const auto [status, output] =
      run_with_file_size_limit(1, fmt::format("run {} --calib {} --sync --allow-degraded --out {}", quoted(data),
                                              calibration(), quoted(dir / "out")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(contains(output, ": write failed")) << output;
  EXPECT_EQ(leftovers(dir / "out", {"trajectory.txt", "trajectory.csv", "frames.csv", "summary.json"}),
            std::vector<std::string>{});
}

TEST(FullDisk, SimulateLeavesNoPartialSequence) {
  // On 9cb03b6: a partial mav0/ (and no sequence.json) stayed behind.
  const fs::path dir = work_dir("simulate");
  const auto [status, output] = run_with_file_size_limit(
      8, fmt::format("simulate {} --max-frames 3 --ss 1 --edge-ss 1 --quiet", quoted(dir / "out")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(contains(output, ".png: cannot write PNG: Write Error: File too large")) << output;
  EXPECT_EQ(leftovers(dir / "out", {"mav0", "calib.json", "sequence.json"}), std::vector<std::string>{});
}

TEST(FullDisk, ConvertLeavesNoPartialDataset) {
  const fs::path dir = work_dir("convert");
  const fs::path data = recording(dir, 4);
  const auto [status, output] =
      run_with_file_size_limit(8, fmt::format("convert {} {}", quoted(data), quoted(dir / "out")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(contains(output, ".png")) << output;
  EXPECT_EQ(leftovers(dir / "out", {"mav0"}), std::vector<std::string>{});
}

TEST(FullDisk, CalibConvertLeavesNoTemporary) {
  // On 9cb03b6: the error was reported, but OUT.json.tmp stayed behind.
  const fs::path dir = work_dir("calib");
  const auto [status, output] =
      run_with_file_size_limit(1, fmt::format("calib convert {} {}", calibration(), quoted(dir / "out.json")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(contains(output, "write failed")) << output;
  EXPECT_TRUE(fs::is_empty(dir)) << leftovers(dir, {}).size();
}

TEST(FullDisk, BenchFailsNamingTheFile) {
  const fs::path dir = work_dir("bench");
  const fs::path data = recording(dir, 20);
  const auto [status, output] = run_with_file_size_limit(
      1, fmt::format("bench {} --calib {} --frontends cpu --out {}", quoted(data), calibration(), quoted(dir / "out")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(contains(output, "write failed")) << output;
  EXPECT_EQ(leftovers(dir / "out", {"trajectory.txt", "frames.csv", "summary.json", "bench.json", "table.txt"}),
            std::vector<std::string>{});
}

/// Starts `args`, sends `signal_number` once `ready` is in its output, and returns the exit status.
int interrupt(const std::vector<std::string>& args, const fs::path& log, const std::string& ready, int signal_number,
              std::string* output) {
  test::ChildProcess child(args, log);
  if (!child.started()) return -2;
  if (!child.wait_for_output(ready)) {
    *output = child.output();
    return -3;
  }
  child.signal(signal_number);
  const int status = child.wait_exit();
  *output = child.output();
  return status;
}

TEST(LongCommandSignals, TrackWritesTheFramesSoFarMarkedInterrupted) {
  // On 9cb03b6: killed by the signal, no summary.json.
  const fs::path dir = work_dir("track_signal");
  const fs::path data = recording(dir, 300);
  std::string output;
  const int status =
      interrupt({VKVIO_APP_PATH, "track", data.string(), "--calib", test::synthetic_recording_calibration().string(),
                 "--threads", "1", "--out", (dir / "out").string()},
                dir / "track.log", "track: 300 frames", SIGTERM, &output);
  ASSERT_EQ(status, 143) << output;
  EXPECT_TRUE(contains(output, "interrupted by signal 15 (SIGTERM) after")) << output;
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_LT(summary["frames"].get<std::size_t>(), 300u);
  EXPECT_EQ(summary["frames_expected"].get<std::size_t>(), 300u);
  EXPECT_TRUE(fs::exists(dir / "out" / "keypoints.csv"));
}

TEST(LongCommandSignals, ConvertWritesACompleteShorterDatasetMarkedInterrupted) {
  const fs::path dir = work_dir("convert_signal");
  const fs::path data = recording(dir, 300);
  std::string output;
  const int status = interrupt({VKVIO_APP_PATH, "convert", data.string(), (dir / "out").string()}, dir / "convert.log",
                               "300 frames", SIGHUP, &output);
  ASSERT_EQ(status, 129) << output;
  EXPECT_TRUE(contains(read_text(dir / "out" / "INTERRUPTED.txt"), "was stopped by signal 1")) << output;
  EXPECT_TRUE(fs::exists(dir / "out" / "mav0" / "cam0" / "data.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "mav0" / "imu0" / "data.csv"));
  EXPECT_FALSE(fs::exists(dir / "out" / ".vkvio-staging.tmp"));
}

TEST(LongCommandSignals, SimulateWritesTheFramesSoFarMarkedInterrupted) {
  const fs::path dir = work_dir("simulate_signal");
  std::string output;
  const int status = interrupt(
      {VKVIO_APP_PATH, "simulate", (dir / "out").string(), "--ss", "1", "--edge-ss", "1", "--max-frames", "400"},
      dir / "simulate.log", "simulate: 0/", SIGINT, &output);
  ASSERT_EQ(status, 130) << output;
  const nlohmann::json sequence = nlohmann::json::parse(read_text(dir / "out" / "sequence.json"));
  EXPECT_TRUE(sequence["interrupted"].get<bool>());
  EXPECT_LT(sequence["frames"]["count"].get<std::size_t>(), 400u);
}

TEST(LongCommandSignals, BenchWritesTheTableOfWhatRanAndMarksIt) {
  const fs::path dir = work_dir("bench_signal");
  const fs::path data = recording(dir, 200);
  std::string output;
  const int status =
      interrupt({VKVIO_APP_PATH, "bench", data.string(), "--calib", test::synthetic_recording_calibration().string(),
                 "--frontends", "cpu", "--threaded", "--out", (dir / "out").string()},
                dir / "bench.log", "running recording_cpu", SIGTERM, &output);
  ASSERT_EQ(status, 143) << output;
  EXPECT_TRUE(contains(read_text(dir / "out" / "failed.txt"), "interrupted: stopped by signal 15")) << output;
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "out" / "recording_cpu" / "summary.json"));
  EXPECT_TRUE(summary["extra"]["interrupted"].get<bool>());
}

/// A KITTI raw drive without IMU data, with a camera-only Basalt calibration beside it as the
/// one shipped with ../shared's drive 0001: every IMU field 0 (imu_update_rate 0, no noise).
fs::path kitti_drive(const fs::path& dir) {
  io::test_fixtures::write_kitti_drive_0001_layout(dir / "drive");
  camera::Calibration calib = io::load_calibration(dir / "drive" / "calib_cam_to_cam.txt");
  calib.imu.imu_update_rate_hz = 0.0;
  calib.imu.accel_noise_std.setZero();
  calib.imu.gyro_noise_std.setZero();
  calib.imu.accel_bias_std.setZero();
  calib.imu.gyro_bias_std.setZero();
  io::save_calibration_json(calib, dir / "drive" / "basalt_calib.json");
  return dir / "drive";
}

TEST(ChecksFitTheCommand, TrackRunsOnACameraOnlyKittiCalibration) {
  // On 9cb03b6: "value0.imu_update_rate = 0 Hz must be > 0", exit 1, for a command without IMU.
  const fs::path dir = work_dir("kitti_track");
  const fs::path drive = kitti_drive(dir);
  const auto [status, output] =
      test::run_capture(fmt::format("{} track {} --calib {} --out {}", app(), quoted(drive),
                                    quoted(drive / "basalt_calib.json"), quoted(dir / "out")));
  EXPECT_EQ(status, 0) << output;
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json")) << output;
}

TEST(ChecksFitTheCommand, RunNamesTheMissingImuFirstAndInfoSaysRunWouldRefuse) {
  // On 9cb03b6: run named imu_update_rate before the missing IMU; info --calib said the checks
  // of vkvio run pass.
  const fs::path dir = work_dir("kitti_run");
  const fs::path drive = kitti_drive(dir);
  const std::string calib = quoted(drive / "basalt_calib.json");
  const auto [run_status, run_output] =
      test::run_capture(fmt::format("{} run {} --calib {} --out {}", app(), quoted(drive), calib, quoted(dir / "out")));
  EXPECT_EQ(run_status, 1) << run_output;
  EXPECT_EQ(run_output.rfind("error: " + drive.string() + ": the dataset has no IMU", 0), 0u) << run_output;
  EXPECT_FALSE(contains(run_output, "imu_update_rate")) << run_output;
  EXPECT_FALSE(contains(run_output, "noise")) << run_output;
  const auto [info_status, info_output] =
      test::run_capture(fmt::format("{} info {} --calib {}", app(), quoted(drive), calib));
  EXPECT_EQ(info_status, 1) << info_output;
  EXPECT_TRUE(contains(info_output, "vkvio run: refused, 1 error(s)")) << info_output;
  EXPECT_TRUE(contains(info_output, "vkvio track (the frontend alone): the input checks pass")) << info_output;
  EXPECT_FALSE(contains(info_output, "checks pass (")) << info_output;
}

TEST(WrongKindOfFile, ACalibrationGivenAsConfigIsRefusedNamingWhatItIs) {
  // On 9cb03b6: it ran silently on the default config.
  const fs::path dir = work_dir("wrong_kind");
  const fs::path data = recording(dir, 5);
  const auto [status, output] =
      test::run_capture(fmt::format("{} run {} --calib {} --config {} --out {}", app(), quoted(data), calibration(),
                                    calibration(), quoted(dir / "out")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(contains(output, "this is a camera calibration (value0.intrinsics, value0.T_imu_cam), not a config"))
      << output;
  EXPECT_TRUE(contains(output, "give it as --calib")) << output;
}

TEST(Progress, TrackWritesPlainLinesIntoAPipe) {
  // On 9cb03b6: "\rframe 1/…" in-place lines went into pipes and log files.
  const fs::path dir = work_dir("track_pipe");
  const fs::path data = recording(dir, 5);
  const auto [status, output] = test::run_capture(
      fmt::format("{} track {} --calib {} --out {}", app(), quoted(data), calibration(), quoted(dir / "out")));
  EXPECT_EQ(status, 0) << output;
  EXPECT_FALSE(contains(output, "\r")) << output;
  EXPECT_TRUE(contains(output, "frame 5/5: cam0 ")) << output;
}

TEST(StaleTemporaries, ARunAfterASigkillWhileWritingRemovesThemNamingTheHiddenPaths) {
  // On 9cb03b6: refused as holding "summary.json", which ls does not show.
  const fs::path dir = work_dir("stale");
  const fs::path data = recording(dir, 5);
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / ".summary.json.tmp") << "{";
  const auto [status, output] = test::run_capture(fmt::format("{} run {} --calib {} --allow-degraded --out {}", app(),
                                                              quoted(data), calibration(), quoted(dir / "out")));
  EXPECT_EQ(status, 0) << output;
  EXPECT_TRUE(contains(output, "warning: " + (dir / "out" / ".summary.json.tmp").string() +
                                   ": removed a temporary left by a vkvio that was stopped while writing"))
      << output;
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
}

TEST(ArgumentChecks, RunAndTrackNameTheOptionAndTheAllowedRange) {
  // On 9cb03b6 these ran: --threads -3 as the default, --max-frames 0 as an empty run, and
  // --realtime -1 failed naming "playback", not the option.
  const fs::path dir = work_dir("arguments");
  const fs::path data = recording(dir, 5);
  const std::string run =
      fmt::format("{} run {} --calib {} --out {} ", app(), quoted(data), calibration(), quoted(dir / "out"));
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--threads -3", "error: --threads -3: expected a thread count >= 0 (0 = all cores)"},
           {"--max-frames 0", "error: --max-frames 0: expected a frame count >= 1"},
           {"--realtime -1", "error: --realtime -1: expected 0 (as fast as possible) or a speed factor > 0"}}) {
    const auto [status, output] = test::run_capture(run + args);
    EXPECT_EQ(status, 1) << args << ": " << output;
    EXPECT_TRUE(contains(output, message)) << args << ": " << output;
  }
  const auto [status, output] = test::run_capture(fmt::format("{} track {} --calib {} --threads -3 --out {}", app(),
                                                              quoted(data), calibration(), quoted(dir / "track")));
  EXPECT_EQ(status, 1) << output;
  EXPECT_TRUE(contains(output, "error: --threads -3: expected a thread count >= 0")) << output;
  EXPECT_FALSE(fs::exists(dir / "out")) << "checked before any output";
}

TEST(ExitCodes, EveryExitCodeIsDocumentedInTheHelp) {
  // On 9cb03b6 a missing option exited 106 and a bad value 105, documented nowhere.
  const auto [missing_status, missing_output] = test::run_capture(app() + " run");
  EXPECT_EQ(missing_status, 106) << missing_output;
  const auto [help_status, help] = test::run_capture(app() + " --help");
  EXPECT_EQ(help_status, 0) << help;
  for (const char* code :
       {"1 an error", "2 run", "128+N", "129 SIGHUP", "130", "143", "105 a value", "106 a required"}) {
    EXPECT_TRUE(contains(help, code)) << code << " in " << help;
  }
}

}  // namespace
}  // namespace vkvio
