// SPDX-License-Identifier: BSD-3-Clause
// Absolute and relative trajectory error, as the paper reports them (ATE SE(3)-aligned, RTE Δ = 6).
#pragma once

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "vkvio/eval/alignment.hpp"
#include "vkvio/eval/association.hpp"

namespace vkvio::eval {

struct TrajectoryEvalOptions {
  AlignmentMode alignment = AlignmentMode::Se3;
  std::size_t rte_delta_frames = 6;  ///< the paper's Δ
  int64_t max_gt_gap_ns = kDefaultMaxGroundTruthGapNs;
};

/// RMSE, mean, median and max of a set of error norms (metres).
struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double max = 0.0;

  [[nodiscard]] static ErrorStats from(const std::vector<double>& errors);
};

struct TrajectoryEvaluation {
  TrajectoryEvalOptions options;
  Alignment alignment;
  ErrorStats ate;                   ///< |p_gt − align(p_est)| over all associated poses
  ErrorStats rte;                   ///< relative translation error over Δ estimate frames
  std::size_t num_estimated = 0;    ///< poses in the estimate file
  std::size_t skipped_outside = 0;  ///< see AssociatedPoses
  std::size_t skipped_gap = 0;
  std::vector<double> ate_errors_m;  ///< per associated pose, in estimate order
};

/// ATE errors after aligning with `alignment` (computed from the same pairs by the caller).
[[nodiscard]] std::vector<double> absolute_errors(const AssociatedPoses& pairs, const Alignment& alignment);

/// For each associated pose i whose estimate frame i + Δ is associated too: the norm of the
/// translation of (G_i⁻¹ G_{i+Δ})⁻¹ (E_i⁻¹ E_{i+Δ}), with E scaled by the alignment's scale (a
/// rigid alignment leaves relative poses unchanged). Equals |t_rel_est − t_rel_gt|.
[[nodiscard]] std::vector<double> relative_translation_errors(const AssociatedPoses& pairs, std::size_t delta_frames,
                                                              double scale = 1.0);

/// Associates, aligns and measures. Throws vkvio::Error when fewer than 2 poses associate.
[[nodiscard]] TrajectoryEvaluation evaluate_trajectory(const io::Trajectory& estimate,
                                                       const io::Trajectory& ground_truth,
                                                       const TrajectoryEvalOptions& options = {});

/// The `vkvio eval --json` object: ate_rmse_m, ate_mean_m, ate_median_m, ate_max_m, rte_rmse_m,
/// rte_mean_m, rte_median_m, n, n_rte, n_estimated, skipped_*, align, rte_delta, scale, alignment.
[[nodiscard]] nlohmann::json to_json(const TrajectoryEvaluation& evaluation);

}  // namespace vkvio::eval
