// SPDX-License-Identifier: BSD-3-Clause
// `vkvio run` end to end on a 15 s simulated EuRoC sequence (`vkvio simulate`: the real V1_01
// trajectory, rendered stereo images of the room scene, synthesised IMU: images, IMU, GT and
// calibration agree exactly), and on damaged copies of it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/core/image.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

// Measured 0.0018 m (synchronous, CPU frontend, 297 frames of `vkvio simulate`; 0.0010 m on the
// 301 frames of ../shared/tools/semisynth's render of the same window). Basalt reaches 0.032 m
// over the whole 143 s of V1_01 with the real IMU (shared/reference/basalt_results.md); 15 s with
// an IMU that agrees exactly with the images should stay well below that, while a broken estimator
// (wrong frame, sign, scale or time) drifts by decimetres to metres. 2 cm leaves room for other
// machines' float rounding and thread timing without hiding a real regression.
constexpr double kAteBoundM = 0.02;

using test::read_text;

std::size_t count_data_lines(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') ++n;
  }
  return n;
}

/// Renders (or reuses) a sequence with `vkvio simulate` into the test work folder, once per build
/// tree and set of arguments (tests/support/simulate_cached.sh caches it and serialises parallel
/// test processes). Empty when it cannot be made; `why` then says why.
fs::path simulate(const std::string& name, const std::string& args, std::string& why) {
  const fs::path work = VKVIO_TEST_WORK_DIR;
  fs::create_directories(work);
  const fs::path script = fs::path(VKVIO_SOURCE_DIR) / "tests" / "support" / "simulate_cached.sh";
  const fs::path listing = work / (name + ".out");
  const std::string command = "bash '" + script.string() + "' '" + VKVIO_APP_PATH + "' '" + (work / name).string() +
                              "' " + args + " > '" + listing.string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    why = "simulate_cached.sh failed: " + read_text(listing);
    return {};
  }
  return work / name;
}

fs::path data_file(const std::string& relative) { return fs::path(VKVIO_SOURCE_DIR) / "data" / relative; }

/// The main sequence: the first 15 s of V1_01 (the still start, then flight).
fs::path sequence(std::string& why) {
  static std::string error;
  static const fs::path path =
      simulate("v101_sim_0_15",
               "--trajectory '" + data_file("trajectories/V101_body.csv").string() + "' --calib '" +
                   data_file("calib/basalt_euroc_ds_calib.json").string() + "' --scene '" +
                   data_file("scenes/room.json").string() + "' --t-start 0 --t-end 15 --seed 1 --threads 2",
               error);
  why = error;
  return path;
}

struct RunOutput {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
  fs::path dir;
};

RunOutput run_vkvio(const fs::path& dataset, const fs::path& out, const std::string& extra_args) {
  RunOutput r;
  r.dir = out;
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  const fs::path log = out.string() + ".log";
  const std::string command = std::string("'") + VKVIO_APP_PATH + "' run '" + dataset.string() + "' --calib '" +
                              (dataset / "calib.json").string() + "' --config '" +
                              data_file("config/euroc.json").string() + "' --frontend cpu --out '" + out.string() +
                              "' " + extra_args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_text(log);
  return r;
}

nlohmann::json summary_of(const RunOutput& r) { return nlohmann::json::parse(read_text(r.dir / "summary.json")); }

#define VKVIO_REQUIRE_SEQUENCE(var)         \
  std::string why_##var;                    \
  const fs::path var = sequence(why_##var); \
  ASSERT_FALSE(var.empty()) << why_##var

/// A copy of the sequence whose files are hard links (cheap); edit by replacing files, never in place.
fs::path linked_copy(const fs::path& sequence_dir, const std::string& name) {
  const fs::path copy = fs::path(VKVIO_TEST_WORK_DIR) / name;
  fs::remove_all(copy);
  fs::copy(sequence_dir, copy, fs::copy_options::recursive | fs::copy_options::create_hard_links);
  return copy;
}

/// Rewrites imu0/data.csv through `edit(line_number, line) -> replacement or "" to delete`.
template <typename Edit>
void edit_imu(const fs::path& dataset, Edit edit) {
  const fs::path path = dataset / "mav0" / "imu0" / "data.csv";
  std::vector<std::string> lines;
  {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  fs::remove(path);  // break the hard link
  std::ofstream out(path);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string replaced = edit(i + 1, lines[i]);
    if (!replaced.empty()) out << replaced << "\n";
  }
}

std::vector<std::string> frame_files(const fs::path& dataset, int cam) {
  std::vector<std::string> names;
  std::ifstream in(dataset / "mav0" / ("cam" + std::to_string(cam)) / "data.csv");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    names.push_back(line.substr(line.find(',') + 1));
  }
  return names;
}

TEST(EndToEnd, SynchronousCpuRunOnARenderedSequenceStaysWithinTheAteBound) {
  VKVIO_REQUIRE_SEQUENCE(seq);
  const RunOutput r = run_vkvio(seq, fs::path(VKVIO_TEST_WORK_DIR) / "e2e_sync", "--sync");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::size_t frames = frame_files(seq, 0).size();
  // Every frame has a pose (the first is the static initialisation).
  EXPECT_GE(count_data_lines(r.dir / "trajectory.txt"), frames - 1);
  EXPECT_EQ(count_data_lines(r.dir / "trajectory.csv"), count_data_lines(r.dir / "trajectory.txt"));
  EXPECT_EQ(count_data_lines(r.dir / "frames.csv"), frames + 1);  // + the header line
  const nlohmann::json s = summary_of(r);
  ASSERT_TRUE(s["ate_rmse_m"].is_number()) << s.dump(2);
  std::printf("end-to-end ATE %.4f m, RTE %.4f m over %zu frames (synchronous, CPU frontend)\n",
              s["ate_rmse_m"].get<double>(), s["rte_rmse_m"].get<double>(), frames);
  EXPECT_LT(s["ate_rmse_m"].get<double>(), kAteBoundM);
  EXPECT_GT(s["fps"].get<double>(), 0.0);
}

TEST(EndToEnd, SynchronousRunsAreBitIdentical) {
  VKVIO_REQUIRE_SEQUENCE(seq);
  const RunOutput a = run_vkvio(seq, fs::path(VKVIO_TEST_WORK_DIR) / "e2e_det_a", "--sync --max-frames 60");
  const RunOutput b = run_vkvio(seq, fs::path(VKVIO_TEST_WORK_DIR) / "e2e_det_b", "--sync --max-frames 60");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const std::string ta = read_text(a.dir / "trajectory.csv");
  EXPECT_GT(count_data_lines(a.dir / "trajectory.csv"), 50u);
  EXPECT_EQ(ta, read_text(b.dir / "trajectory.csv"));
}

TEST(EndToEnd, ThreadedRunProducesATrajectory) {
  VKVIO_REQUIRE_SEQUENCE(seq);
  const RunOutput r = run_vkvio(seq, fs::path(VKVIO_TEST_WORK_DIR) / "e2e_threaded", "--max-frames 120");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GE(count_data_lines(r.dir / "trajectory.csv"), 119u);
  const nlohmann::json s = summary_of(r);
  ASSERT_TRUE(s["ate_rmse_m"].is_number());
  EXPECT_LT(s["ate_rmse_m"].get<double>(), kAteBoundM);
}

TEST(EndToEnd, AnImuGapOfOneSecondIsReportedAndTheRunContinues) {
  VKVIO_REQUIRE_SEQUENCE(seq);
  const fs::path data = linked_copy(seq, "bad_imu_gap");
  const auto frames = frame_files(data, 0);
  const int64_t t0 = std::stoll(frames[20].substr(0, frames[20].find('.')));
  edit_imu(data, [&](std::size_t, const std::string& line) -> std::string {
    if (line[0] == '#') return line;
    const int64_t t = std::stoll(line.substr(0, line.find(',')));
    return (t > t0 && t < t0 + 1'000'000'000) ? "" : line;
  });
  const RunOutput r = run_vkvio(data, fs::path(VKVIO_TEST_WORK_DIR) / "bad_imu_gap_out", "--sync --max-frames 80");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: IMU gap of 1.0"), std::string::npos) << r.output;
  EXPECT_GE(count_data_lines(r.dir / "trajectory.csv"), 79u);
}

TEST(EndToEnd, ANonFiniteImuValueIsAnErrorNamingTheLine) {
  VKVIO_REQUIRE_SEQUENCE(seq);
  const fs::path data = linked_copy(seq, "bad_imu_nan");
  edit_imu(data, [](std::size_t number, const std::string& line) -> std::string {
    if (number != 101) return line;
    std::string bad = line;
    const auto comma = bad.rfind(',');
    return bad.substr(0, comma + 1) + "nan";
  });
  const RunOutput r = run_vkvio(data, fs::path(VKVIO_TEST_WORK_DIR) / "bad_imu_nan_out", "--sync --max-frames 20");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("imu0/data.csv:101"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not a finite number"), std::string::npos) << r.output;
}

TEST(EndToEnd, ADroppedImageDropsItsFrameOnly) {
  VKVIO_REQUIRE_SEQUENCE(seq);
  const fs::path data = linked_copy(seq, "bad_dropped_frame");
  const auto names = frame_files(data, 1);
  fs::remove(data / "mav0" / "cam1" / "data" / names[30]);
  const RunOutput r =
      run_vkvio(data, fs::path(VKVIO_TEST_WORK_DIR) / "bad_dropped_frame_out", "--sync --max-frames 60");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_data_lines(r.dir / "frames.csv"), 60u + 1u);  // the next frame takes its place
  EXPECT_GE(count_data_lines(r.dir / "trajectory.csv"), 59u);
}

TEST(EndToEnd, FramesWithoutFeaturesDoNotStopTheRun) {
  VKVIO_REQUIRE_SEQUENCE(seq);
  const fs::path data = linked_copy(seq, "bad_black_frames");
  for (int cam = 0; cam < 2; ++cam) {
    const auto names = frame_files(data, cam);
    for (int i = 40; i < 43; ++i) {
      const fs::path png = data / "mav0" / ("cam" + std::to_string(cam)) / "data" / names[static_cast<std::size_t>(i)];
      fs::remove(png);
      io::write_png(png, Image8(752, 480, 0));  // black: no corner anywhere
    }
  }
  const RunOutput r = run_vkvio(data, fs::path(VKVIO_TEST_WORK_DIR) / "bad_black_frames_out", "--sync --max-frames 70");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_data_lines(r.dir / "frames.csv"), 70u + 1u);
  // The backend carries on on the IMU, and tracking picks up again after the black frames.
  EXPECT_GE(count_data_lines(r.dir / "trajectory.csv"), 60u);
}

}  // namespace
}  // namespace vkvio

namespace vkvio {
namespace {

TEST(EndToEnd, SimulatedFaultsDoNotStopTheRunAndKeepTheEstimateClose) {
  // The first 9 s of V1_01 (still until ~4 s, then flight) with the simulator's faults in the
  // moving part: an exposure drop, two saturated frames, two dropped frames, 1 ms timestamp jitter
  // and a 3 ms camera-IMU clock offset.
  std::string why;
  const fs::path seq =
      simulate("v101_sim_faults_0_9",
               "--trajectory '" + data_file("trajectories/V101_body.csv").string() + "' --calib '" +
                   data_file("calib/basalt_euroc_ds_calib.json").string() + "' --scene '" +
                   data_file("scenes/room.json").string() +
                   "' --t-start 0 --t-end 9 --seed 2 --threads 2 --exposure 100-115:0.4 --saturate 0:120-121 "
                   "--drop-frames 130-131 --jitter 1 --time-offset 3",
               why);
  ASSERT_FALSE(seq.empty()) << why;
  const std::size_t frames = frame_files(seq, 0).size();
  const nlohmann::json made = nlohmann::json::parse(read_text(seq / "sequence.json"));
  const int64_t span_ns =
      made["frames"]["last_capture_ns"].get<int64_t>() - made["frames"]["first_capture_ns"].get<int64_t>();
  ASSERT_EQ(frames, static_cast<std::size_t>(span_ns / 50'000'000 + 1 - 2));  // 20 Hz, 2 dropped
  const RunOutput r = run_vkvio(seq, fs::path(VKVIO_TEST_WORK_DIR) / "e2e_sim_faults", "--sync");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GE(count_data_lines(r.dir / "trajectory.csv"), frames - 1);
  const nlohmann::json s = summary_of(r);
  ASSERT_TRUE(s["ate_rmse_m"].is_number()) << s.dump(2);
  std::printf("simulated faults: ATE %.4f m over %zu frames\n", s["ate_rmse_m"].get<double>(), frames);
  // Without faults this window gives millimetres; 5 cm is "still tracking", a lost or diverged
  // estimate is metres off.
  EXPECT_LT(s["ate_rmse_m"].get<double>(), 0.05);
}

}  // namespace
}  // namespace vkvio
