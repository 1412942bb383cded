// SPDX-License-Identifier: BSD-3-Clause
// `vkvio run` on copies of the real EuRoC frames (data/euroc_v101_frames: 12 frames, 0.55 s, IMU to
// 0.5 s after the last) with one input fault each: the checks before the first frame stop a run that cannot work with
// the reason, and narrow one whose IMU covers only part of the images. Every run has a time limit: on the main of
// before these checks, an IMU ending early hung the threaded pipeline.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_text.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kFirstFrameNs = 1403715274312143104;  // the first frame of data/euroc_v101_frames

using test::contains;
using test::read_text;

fs::path source_dataset() { return test::real_euroc_dir(); }
fs::path euroc_calibration() { return fs::path(VKVIO_SOURCE_DIR) / "data" / "calib" / "basalt_euroc_ds_calib.json"; }

/// A copy of the dataset: CSV files copied (to be edited), image folders as symbolic links.
fs::path dataset_copy(const std::string& name) {
  const fs::path root = fs::path(VKVIO_TEST_WORK_DIR) / "input_faults" / name;
  fs::remove_all(root);
  const fs::path src = source_dataset() / "mav0";
  for (const char* cam : {"cam0", "cam1"}) {
    fs::create_directories(root / "mav0" / cam);
    fs::create_directory_symlink(src / cam / "data", root / "mav0" / cam / "data");
    fs::copy_file(src / cam / "data.csv", root / "mav0" / cam / "data.csv");
  }
  for (const char* folder : {"imu0", "state_groundtruth_estimate0"}) {
    fs::create_directories(root / "mav0" / folder);
    fs::copy_file(src / folder / "data.csv", root / "mav0" / folder / "data.csv");
  }
  return root;
}

/// Rewrites a CSV through `edit(data line index from 0, line) -> replacement, "" to delete`.
void edit_csv(const fs::path& path, const std::function<std::string(std::size_t, const std::string&)>& edit) {
  std::vector<std::string> lines;
  {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  fs::permissions(path, fs::perms::owner_write, fs::perm_options::add);
  std::ofstream out(path, std::ios::trunc);
  std::size_t data_index = 0;
  for (const std::string& line : lines) {
    if (line.empty() || line[0] == '#') {
      out << line << "\n";
      continue;
    }
    const std::string replaced = edit(data_index++, line);
    if (!replaced.empty()) out << replaced << "\n";
  }
}

int64_t timestamp_of(const std::string& line) { return std::stoll(line.substr(0, line.find(','))); }

struct RunResult {
  int exit_code = -1;
  std::string output;
  fs::path out;
};

/// `vkvio run` with a 5-minute limit (exit 124 when it hangs), threaded unless `args` says --sync.
RunResult run_vkvio(const fs::path& dataset, const std::string& args, const fs::path& calib = euroc_calibration(),
                    const std::string& env = "") {
  RunResult r;
  r.out = dataset.string() + "_out";
  fs::remove_all(r.out);
  const fs::path log = dataset.string() + ".log";
  const std::string command = env + " timeout 300 '" + VKVIO_APP_PATH + "' run '" + dataset.string() + "' --calib '" +
                              calib.string() + "' --out '" + r.out.string() + "' --max-frames 40 " + args + " > '" +
                              log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_text(log);
  return r;
}

TEST(InputFaults, AnImuEndingBeforeTheImagesWarnsAndRunsTheCoveredFramesThreaded) {
  const fs::path d = dataset_copy("imu_ends_early");
  // The IMU stops 0.3 s after the first frame: frames 0-6 have IMU, 7-11 do not.
  edit_csv(d / "mav0" / "imu0" / "data.csv", [](std::size_t, const std::string& line) {
    return timestamp_of(line) <= kFirstFrameNs + 300'000'000 ? line : "";
  });
  const RunResult r = run_vkvio(d, "");  // threaded: hung forever before the check
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "the IMU ends 0.250 s before the last frame: the last 5 frames")) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(read_text(r.out / "summary.json"));
  EXPECT_EQ(summary["extra"]["frames_pushed"].get<int>(), 7);
}

TEST(InputFaults, AnImuWhollyAfterTheImagesIsAnError) {
  const fs::path d = dataset_copy("imu_after");
  // A 10 s clock offset: the run exited 0 with ATE 0.14-0.26 m and no warning before the check.
  edit_csv(d / "mav0" / "imu0" / "data.csv", [](std::size_t, const std::string& line) {
    return std::to_string(timestamp_of(line) + 10'000'000'000) + line.substr(line.find(','));
  });
  const RunResult r = run_vkvio(d, "--sync");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "error: " + (d / "mav0" / "imu0" / "data.csv").string() +
                                     ": the IMU lies wholly after the images (9.450 s after them; a clock offset?)"))
      << r.output;
  EXPECT_FALSE(fs::exists(r.out / "trajectory.txt"));
}

TEST(InputFaults, InfoWithACalibrationRunsTheChecksWithoutRunning) {
  const fs::path d = dataset_copy("info_imu_after");
  edit_csv(d / "mav0" / "imu0" / "data.csv", [](std::size_t, const std::string& line) {
    return std::to_string(timestamp_of(line) + 10'000'000'000) + line.substr(line.find(','));
  });
  const std::string command = std::string("'") + VKVIO_APP_PATH + "' info '" + d.string() + "' --calib '" +
                              euroc_calibration().string() + "' > '" + d.string() + ".info' 2>&1";
  const int status = std::system(command.c_str());
  const std::string output = read_text(d.string() + ".info");
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1) << output;
  EXPECT_TRUE(contains(output, "the IMU lies wholly after the images")) << output;
  const std::string clean = std::string("'") + VKVIO_APP_PATH + "' info '" + source_dataset().string() + "' --calib '" +
                            euroc_calibration().string() + "' > '" + d.string() + ".clean' 2>&1";
  EXPECT_EQ(std::system(clean.c_str()), 0);
  EXPECT_TRUE(contains(read_text(d.string() + ".clean"), "vkvio run: the input checks pass (12 of 12 frames"));
}

TEST(InputFaults, AnImuStartingAfterTheImagesSkipsTheFramesBeforeIt) {
  const fs::path d = dataset_copy("imu_starts_late");
  edit_csv(d / "mav0" / "imu0" / "data.csv", [](std::size_t, const std::string& line) {
    return timestamp_of(line) >= kFirstFrameNs + 300'000'000 ? line : "";
  });
  const RunResult r = run_vkvio(d, "--sync");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "the first 6 frames (before t_ns 1403715274612143104) have no IMU and are skipped"))
      << r.output;
  const std::string trajectory = read_text(r.out / "trajectory.csv");
  EXPECT_FALSE(contains(trajectory, "\n1403715274312143104,")) << "the first frame has a pose";
  EXPECT_TRUE(contains(trajectory, "\n1403715274612143104,")) << trajectory.substr(0, 300);
}

TEST(InputFaults, AFrameTimestampInSecondsIsAnErrorNamingTheLine) {
  const fs::path d = dataset_copy("frame_in_seconds");
  // Only the first line in seconds: before, the run exited 0 with poses 1e19 m away.
  edit_csv(d / "mav0" / "cam0" / "data.csv", [](std::size_t i, const std::string& line) {
    if (i != 0) return line;
    const std::string t = line.substr(0, line.find(','));
    return t.substr(0, 10) + "." + t.substr(10) + line.substr(line.find(','));
  });
  const RunResult r = run_vkvio(d, "--sync");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "cam0/data.csv:2: field 1 (timestamp [ns]) = '1403715274.312143104' has a fraction"))
      << r.output;
}

TEST(InputFaults, BothCamerasAtOnePoseIsAnErrorThatForceAccepts) {
  const fs::path d = dataset_copy("same_pose");
  nlohmann::json calib = nlohmann::json::parse(read_text(euroc_calibration()));
  calib["value0"]["T_imu_cam"][1] = calib["value0"]["T_imu_cam"][0];
  const fs::path calib_path = d / "same_pose_calib.json";
  std::ofstream(calib_path) << calib.dump();
  // Before: exit 0, 0 landmarks in every frame.
  const RunResult r = run_vkvio(d, "--sync", calib_path);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "put cameras 0 and 1 at one optical centre")) << r.output;
  EXPECT_TRUE(contains(r.output, "[--force accepts it]")) << r.output;
  // --force runs it; the run's health then says what the warning predicted: vision gave nothing.
  const RunResult forced = run_vkvio(d, "--sync --force", calib_path);
  EXPECT_EQ(forced.exit_code, 2) << forced.output;
  EXPECT_TRUE(contains(forced.output, "(accepted: --force)")) << forced.output;
  EXPECT_TRUE(contains(forced.output, "vision contributed to no frame")) << forced.output;
}

TEST(InputFaults, TrackAndBenchRunTheSameChecks) {
  const fs::path d = dataset_copy("track_bench");
  const fs::path config = d / "big_cells.json";
  std::ofstream(config) << R"({"value0": {"config.optical_flow_detection_grid_size": 1000}})";
  const auto run = [&](const std::string& command_line) {
    const std::string log = d.string() + ".cmd.log";
    const int status = std::system(
        (std::string("timeout 300 '") + VKVIO_APP_PATH + "' " + command_line + " > '" + log + "' 2>&1").c_str());
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log));
  };
  // Before: track and bench ran with 0 points in every frame and exited 0.
  const auto [track_status, track_output] =
      run("track '" + d.string() + "' --calib '" + euroc_calibration().string() + "' --config '" + config.string() +
          "' --max-frames 5 --out '" + (d.string() + "_track") + "'");
  EXPECT_EQ(track_status, 1) << track_output;
  EXPECT_TRUE(
      contains(track_output, "optical_flow_detection_grid_size = 1000 px is larger than camera 0's 752x480 image"))
      << track_output;
  const auto [bench_status, bench_output] =
      run("bench '" + d.string() + "' --calib '" + euroc_calibration().string() + "' --config '" + config.string() +
          "' --frontends cpu --max-frames 5 --out '" + (d.string() + "_bench") + "'");
  EXPECT_EQ(bench_status, 1) << bench_output;
  EXPECT_TRUE(contains(bench_output, "no detection cell fits")) << bench_output;
}

TEST(EnvironmentFaults, NoVulkanDriverNamesTheFixAndTheCpuFrontend) {
  const fs::path d = dataset_copy("no_driver");
  const RunResult r =
      run_vkvio(d, "--sync --frontend vulkan", euroc_calibration(), "VK_DRIVER_FILES=/nonexistent.json");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output,
                       "error: Vulkan frontend: vkCreateInstance failed: VK_ERROR_INCOMPATIBLE_DRIVER: no "
                       "usable Vulkan driver"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "VK_DRIVER_FILES=/nonexistent.json")) << r.output;
  EXPECT_TRUE(contains(r.output, "--frontend cpu")) << r.output;
}

TEST(EnvironmentFaults, DevicesWithoutADriverSaysWhatToInstall) {
  const fs::path log = fs::path(VKVIO_TEST_WORK_DIR) / "devices_no_driver.log";
  fs::create_directories(log.parent_path());
  const std::string command = std::string("VK_DRIVER_FILES=/nonexistent.json timeout 60 '") + VKVIO_APP_PATH +
                              "' devices > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  const std::string output = read_text(log);
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1) << output;
  EXPECT_TRUE(contains(output,
                       "error: vkCreateInstance failed: VK_ERROR_INCOMPATIBLE_DRIVER: no usable Vulkan driver "
                       "(install one, e.g. Debian's mesa-vulkan-drivers"))
      << output;
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << output;
}

TEST(EnvironmentFaults, NoDeviceMatchingDeviceNamesTheDevices) {
  const char* driver = std::getenv("VK_DRIVER_FILES");
  if (driver == nullptr || !fs::exists(driver)) GTEST_SKIP() << "no Vulkan driver named by VK_DRIVER_FILES";
  const fs::path d = dataset_copy("no_such_device");
  const RunResult r = run_vkvio(d, "--sync --frontend vulkan --device no-such-gpu");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "--device 'no-such-gpu': no device name contains it (devices: [0]")) << r.output;
  EXPECT_TRUE(contains(r.output, "`vkvio devices` lists them")) << r.output;
}

}  // namespace
}  // namespace vkvio
