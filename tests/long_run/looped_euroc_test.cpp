// SPDX-License-Identifier: BSD-3-Clause
// The short version of the long run (bench/long_run_bench.cpp, BENCHMARKS.md "Long run"): the 12
// real EuRoC frames of data/euroc_v101_frames played 12 times in a row through the threaded
// pipeline. Every lap must give the same answer (nothing dropped at the seams, every frame posed,
// the same ATE) and memory must not grow over the laps by what holding each frame's images would cost.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "test_data.hpp"
#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/frontend/frontend_factory.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/pipeline/long_run.hpp"
#include "vkvio/pipeline/playback.hpp"

namespace vkvio {
namespace {

TEST(LongRun, TwelveLapsOfRealEurocFramesGiveTheSameAnswerWithFlatMemory) {
  const auto data = test::repo_data_dir();
  const auto config_path = data / "config" / "upstream" / "basalt_euroc_config.json";
  const camera::Calibration calib = io::load_calibration(data / "calib" / "basalt_euroc_ds_calib.json");
  const frontend::FrontendConfig fe_config = frontend::load_frontend_config(config_path);
  const backend::BackendConfig be_config = backend::load_backend_config(config_path);
  constexpr std::size_t kLaps = 12;
  const io::LoopedDataset dataset(io::open_dataset(test::real_euroc_dir()), kLaps);

  odometry::OdometryConfig config = odometry::OdometryConfig::from(fe_config, be_config);
  pipeline::configure_for_playback(config, pipeline::PlaybackOptions{});  // threaded, 2 frames in flight
  std::mutex warnings_mutex;                                              // warnings come from the pipeline's threads
  std::vector<std::string> warnings;
  config.on_warning = [&](const std::string& line) {
    std::lock_guard lock(warnings_mutex);
    warnings.push_back(line);
  };
  const std::unique_ptr<odometry::Odometry> pipeline = odometry::make_odometry(config, fe_config, calib, "cpu");
  odometry::Odometry& odometry = *pipeline;
  pipeline::LongRunOptions options;
  options.sample_period_s = 0.5;
  const pipeline::LongRunReport report = pipeline::run_long(dataset, odometry, options);

  ASSERT_EQ(report.laps.size(), kLaps);
  for (const pipeline::LapReport& lap : report.laps) {
    std::printf("lap %zu: %zu frames, %zu poses, ATE %.4f m, RSS %.1f MiB\n", lap.lap, lap.frames, lap.poses,
                lap.ate_rmse_m, lap.rss_mb);
  }
  for (const pipeline::LapReport& lap : report.laps) {
    SCOPED_TRACE(testing::Message() << "lap " << lap.lap);
    EXPECT_EQ(lap.frames, dataset.frames_per_lap());
    EXPECT_EQ(lap.dropped, 0u);
    if (lap.lap > 0) {
      EXPECT_EQ(lap.poses, lap.frames);  // initialised once, tracked through every seam
    }
    ASSERT_TRUE(std::isfinite(lap.ate_rmse_m));
    EXPECT_LT(lap.ate_rmse_m, 0.05);
  }
  // The static MAV: a lap after the first looks like the one before (ATE at the millimetre level).
  const auto [lo, hi] = std::minmax_element(report.laps.begin() + 1, report.laps.end(),
                                            [](const auto& a, const auto& b) { return a.ate_rmse_m < b.ate_rmse_m; });
  EXPECT_LT(hi->ate_rmse_m - lo->ate_rmse_m, 0.01);
  EXPECT_LT((report.laps[kLaps - 1].last_position_m - report.laps[1].last_position_m).norm(), 0.05);
  // Holding each frame's two 752x480 16-bit images would add 1.4 MiB a frame, 165 MiB over the
  // 10 laps compared. (The last lap's RSS comes after the read-ahead drained: laps 0 and
  // kLaps - 2 are compared.)
  EXPECT_LT(report.laps[kLaps - 2].rss_mb - report.laps[0].rss_mb, 40.0);
  // The frontend's tracks (and the KLT templates each carries) stay as many: a still camera once
  // gained cam1 duplicates lap after lap (the frontend test StillCameraCollectsNoDuplicateTracksInCam1
  // shows that mechanism). 20 % is far above the few-point jitter between laps of the threaded pipeline.
  ASSERT_GT(report.laps[1].max_tracked_points, 0u);
  EXPECT_LE(report.laps[kLaps - 1].max_tracked_points, report.laps[1].max_tracked_points * 6 / 5);
  EXPECT_LE(report.max_in_flight, 2u);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

}  // namespace
}  // namespace vkvio
