// SPDX-License-Identifier: BSD-3-Clause
// A long run: a looped recording fed through the pipeline as fast as it goes, with resident memory
// and the frames in the pipeline sampled on a timer, and the ATE of every lap against its own
// ground truth. Memory that is flat after warm-up, an in-flight count that stays bounded and the
// same ATE on every lap say the pipeline holds nothing per frame that it never frees.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "vkvio/io/looped_dataset.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::pipeline {

struct MemorySample {
  double elapsed_s = 0.0;  ///< since the first frame was pushed
  std::size_t frames_pushed = 0;
  std::size_t results = 0;  ///< results taken out of the pipeline so far
  double rss_mb = 0.0;      ///< resident set size, MiB
  /// Bytes malloc has handed out and not got back, MiB (glibc; NaN elsewhere): growing RSS with a
  /// flat heap is fragmentation, with a growing heap it is live data.
  double heap_in_use_mb = 0.0;
};

struct LapReport {
  std::size_t lap = 0;
  std::size_t frames = 0;   ///< results of this lap
  std::size_t poses = 0;    ///< results with a pose
  std::size_t dropped = 0;  ///< results neither Processed nor FrontendOnly
  /// Most points the frontend tracked in one frame of the lap, all cameras: state the frontend
  /// carries per track, which must not grow lap by lap on a looped recording.
  std::size_t max_tracked_points = 0;
  double ate_rmse_m = 0.0;  ///< SE(3)-aligned against the lap's ground truth; NaN without 2 matches
  Eigen::Vector3d last_position_m = Eigen::Vector3d::Zero();  ///< the lap's last estimated position
  double elapsed_s = 0.0;                                     ///< when the lap's last result came out
  double rss_mb = 0.0;                                        ///< resident memory then
};

struct LongRunReport {
  std::vector<MemorySample> samples;
  std::vector<LapReport> laps;
  double wall_s = 0.0;
  std::size_t max_in_flight = 0;  ///< frames pushed but without a result, largest seen after a push

  /// Least-squares slope of resident memory over the samples taken after `after_s`, MiB per hour;
  /// NaN with fewer than 2 such samples.
  [[nodiscard]] double rss_slope_mb_per_hour(double after_s) const;
  /// Least-squares slope against frames pushed of the samples taken after `after_s`, bytes per
  /// frame: of resident memory, or (`heap`) of malloc's bytes in use. NaN with fewer than 2.
  [[nodiscard]] double slope_bytes_per_frame(double after_s, bool heap) const;
};

struct LongRunOptions {
  double sample_period_s = 5.0;
  /// Called from the feeding thread after each lap's ATE is known (progress lines).
  std::function<void(const LapReport&)> on_lap;
};

/// Feeds every frame of `dataset` (and the IMU before it) into `odometry`, taking results after
/// each push, and finishes it. The odometry must be fresh; its results are consumed here.
LongRunReport run_long(const io::LoopedDataset& dataset, odometry::Odometry& odometry,
                       const LongRunOptions& options = {});

}  // namespace vkvio::pipeline
