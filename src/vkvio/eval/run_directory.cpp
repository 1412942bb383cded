// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/run_directory.hpp"

#include <nlohmann/json.hpp>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {

RunSummary write_run_directory(const std::filesystem::path& dir, const RunData& data,
                               const TrajectoryEvalOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw make_error("{}: cannot create run directory: {}", dir.string(), ec.message());

  RunSummary summary = data.summary;
  summary.timing = summarize_timing(data.frames, data.wall_time_s);
  summary.ate_rmse_m.reset();
  summary.rte_rmse_m.reset();
  summary.accuracy = nullptr;

  io::write_trajectory(dir / "trajectory.csv", data.trajectory, io::TrajectoryFormat::Euroc);
  write_frames_csv(dir / "frames.csv", data.frames);
  if (!data.ground_truth.empty()) {
    io::write_trajectory(dir / "groundtruth.csv", data.ground_truth, io::TrajectoryFormat::Euroc);
    try {
      const TrajectoryEvaluation evaluation =
          evaluate_trajectory(io::Trajectory{data.trajectory, {}}, io::Trajectory{data.ground_truth, {}}, options);
      summary.ate_rmse_m = evaluation.ate.rmse;
      if (evaluation.rte.count > 0) summary.rte_rmse_m = evaluation.rte.rmse;
      summary.accuracy = to_json(evaluation);
    } catch (const Error& e) {
      // A run that lost tracking early still has timings worth keeping; the reason goes on record.
      summary.accuracy = {{"error", e.what()}};
    }
  }
  write_run_summary(dir / "summary.json", summary);
  return summary;
}

}  // namespace vkvio::eval
