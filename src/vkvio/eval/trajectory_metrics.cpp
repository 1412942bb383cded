// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "vkvio/core/error.hpp"
#include "vkvio/eval/timing_stats.hpp"

namespace vkvio::eval {

ErrorStats ErrorStats::from(const std::vector<double>& errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_sq += e * e;
    s.max = std::max(s.max, e);
  }
  s.mean = sum / static_cast<double>(s.count);
  s.rmse = std::sqrt(sum_sq / static_cast<double>(s.count));
  s.median = percentile(errors, 50.0);
  return s;
}

std::vector<double> absolute_errors(const AssociatedPoses& pairs, const Alignment& alignment) {
  std::vector<double> errors;
  errors.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    errors.push_back((pairs.T_world_gt[i].translation() - alignment.apply(pairs.T_world_est[i].translation())).norm());
  }
  return errors;
}

std::vector<double> relative_translation_errors(const AssociatedPoses& pairs, std::size_t delta_frames, double scale) {
  VKVIO_ENSURE(delta_frames > 0, "RTE delta must be positive");
  std::unordered_map<std::size_t, std::size_t> pair_of_estimate;
  pair_of_estimate.reserve(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) pair_of_estimate.emplace(pairs.estimate_index[k], k);

  std::vector<double> errors;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto it = pair_of_estimate.find(pairs.estimate_index[k] + delta_frames);
    if (it == pair_of_estimate.end()) continue;
    const std::size_t m = it->second;
    const SE3d gt_rel = pairs.T_world_gt[k].inverse() * pairs.T_world_gt[m];
    const SO3d R_est_k_inv = pairs.T_world_est[k].so3().inverse();
    const Eigen::Vector3d t_est_rel =
        scale * (R_est_k_inv * (pairs.T_world_est[m].translation() - pairs.T_world_est[k].translation()));
    const SE3d est_rel(R_est_k_inv * pairs.T_world_est[m].so3(), t_est_rel);
    errors.push_back((gt_rel.inverse() * est_rel).translation().norm());
  }
  return errors;
}

TrajectoryEvaluation evaluate_trajectory(const io::Trajectory& estimate, const io::Trajectory& ground_truth,
                                         const TrajectoryEvalOptions& options) {
  const AssociatedPoses pairs = associate(estimate, ground_truth, options.max_gt_gap_ns);
  if (pairs.size() < 2) {
    throw make_error(
        "only {} of {} estimated poses fall inside the ground truth ({} before/after it, {} in gaps > {} ms); "
        "check that both use the same clock",
        pairs.size(), estimate.poses.size(), pairs.skipped_outside, pairs.skipped_gap, options.max_gt_gap_ns / 1e6);
  }
  std::vector<Eigen::Vector3d> p_est;
  std::vector<Eigen::Vector3d> p_gt;
  p_est.reserve(pairs.size());
  p_gt.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    p_est.push_back(pairs.T_world_est[i].translation());
    p_gt.push_back(pairs.T_world_gt[i].translation());
  }
  TrajectoryEvaluation result;
  result.options = options;
  result.alignment = align_points(p_est, p_gt, options.alignment);
  result.ate_errors_m = absolute_errors(pairs, result.alignment);
  result.ate = ErrorStats::from(result.ate_errors_m);
  result.rte = ErrorStats::from(relative_translation_errors(pairs, options.rte_delta_frames, result.alignment.scale));
  result.num_estimated = estimate.poses.size();
  result.skipped_outside = pairs.skipped_outside;
  result.skipped_gap = pairs.skipped_gap;
  return result;
}

nlohmann::json to_json(const TrajectoryEvaluation& e) {
  nlohmann::json j;
  j["ate_rmse_m"] = e.ate.rmse;
  j["ate_mean_m"] = e.ate.mean;
  j["ate_median_m"] = e.ate.median;
  j["ate_max_m"] = e.ate.max;
  const auto rte_value = [&](double x) { return e.rte.count == 0 ? nlohmann::json(nullptr) : nlohmann::json(x); };
  j["rte_rmse_m"] = rte_value(e.rte.rmse);
  j["rte_mean_m"] = rte_value(e.rte.mean);
  j["rte_median_m"] = rte_value(e.rte.median);
  j["rte_max_m"] = rte_value(e.rte.max);
  j["n"] = e.ate.count;
  j["n_rte"] = e.rte.count;
  j["n_estimated"] = e.num_estimated;
  j["skipped_outside_gt"] = e.skipped_outside;
  j["skipped_gt_gap"] = e.skipped_gap;
  j["align"] = std::string(to_string(e.options.alignment));
  j["rte_delta"] = e.options.rte_delta_frames;
  j["scale"] = e.alignment.scale;
  const Eigen::Matrix3d R = e.alignment.T_gt_est.so3().matrix();
  const Eigen::Vector3d& t = e.alignment.T_gt_est.translation();
  j["alignment"] = {
      {"R_gt_est", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
      {"t_gt_est_m", {t.x(), t.y(), t.z()}},
      {"scale", e.alignment.scale}};
  return j;
}

}  // namespace vkvio::eval
