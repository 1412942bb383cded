// SPDX-License-Identifier: BSD-3-Clause
// Writing a whole run directory (docs/file_formats.md) from what a run produced.
#pragma once

#include <filesystem>
#include <vector>

#include "vkvio/eval/run_files.hpp"
#include "vkvio/eval/trajectory_metrics.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::eval {

/// What one run of the pipeline produced. The caller fills summary's dataset, frontend, preset,
/// device, pixels_per_frame (and extra); write_run_directory fills timing and accuracy.
struct RunData {
  RunSummary summary;
  std::vector<FrameRecord> frames;
  std::vector<io::StampedPose> trajectory;    ///< estimated T_world_imu, time order
  std::vector<io::StampedPose> ground_truth;  ///< empty when the dataset has none
  double wall_time_s = 0.0;
};

/// Creates `dir` and writes trajectory.csv, frames.csv, groundtruth.csv (when there is ground
/// truth) and summary.json. With ground truth, ATE/RTE use `options` (the paper's: SE(3), Δ = 6);
/// when the trajectories cannot be evaluated (too few poses overlap in time) summary.json gets
/// null ATE/RTE and accuracy {"error": reason}. Returns the summary it wrote.
RunSummary write_run_directory(const std::filesystem::path& dir, const RunData& data,
                               const TrajectoryEvalOptions& options = {});

}  // namespace vkvio::eval
