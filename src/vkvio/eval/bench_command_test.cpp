// SPDX-License-Identifier: BSD-3-Clause
// `vkvio bench` end to end on the real EuRoC frames of data/euroc_v101_frames (CPU frontend; the
// Vulkan one too when this build has it, on whatever driver the test environment pins).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "test_data.hpp"
#include "vkvio/eval/run_files.hpp"

namespace vkvio::eval {
namespace {

using test::run_capture;

TEST(BenchCommand, RunsTheCpuFrontendOnRealEurocFramesAndWritesTheTable) {
  const auto data = test::repo_data_dir();
  const auto out = test::make_temp_dir("bench_command");
  const std::string command = std::string("'") + VKVIO_APP_PATH + "' bench '" + test::real_euroc_dir().string() +
                              "' --calib '" + (data / "calib" / "basalt_euroc_ds_calib.json").string() +
                              "' --config '" + (data / "config" / "upstream" / "basalt_euroc_config.json").string() +
                              "' --frontends cpu --out '" + out.string() + "'";
  const auto [status, output] = run_capture(command);
  ASSERT_EQ(status, 0) << output;
  EXPECT_NE(output.find("FE [ms]"), std::string::npos) << output;
  const auto run_dir = out / "euroc_v101_frames_cpu";
  for (const char* f : {"trajectory.csv", "frames.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(run_dir / f)) << f;
  }
  const RunSummary s = read_run_summary(run_dir / "summary.json");
  EXPECT_EQ(s.frontend, "cpu");
  EXPECT_EQ(s.timing.frames, test::kRealEurocFrames);
  EXPECT_EQ(s.pixels_per_frame, 2 * 752 * 480);
  EXPECT_GT(s.timing.fps, 0.0);
  EXPECT_GT(s.timing.frontend_ms.mean, 0.0);
  std::ifstream in(out / "bench.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["rows"].size(), 1u);
  std::filesystem::remove_all(out);
}

TEST(BenchCommand, RejectsMismatchedCalibrationCount) {
  const std::string ds = test::real_euroc_dir().string();
  const std::string calib = (test::repo_data_dir() / "calib" / "basalt_euroc_ds_calib.json").string();
  const auto [status, output] =
      run_capture(std::string("'") + VKVIO_APP_PATH + "' bench '" + ds + "' '" + ds + "' --calib '" + calib +
                  "' --calib '" + calib + "' --calib '" + calib + "' --out /tmp/vkvio_bench_never");
  EXPECT_EQ(status, 1);
  EXPECT_NE(output.find("2 datasets, 3 calibrations"), std::string::npos) << output;
}

}  // namespace
}  // namespace vkvio::eval
