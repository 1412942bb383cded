// SPDX-License-Identifier: BSD-3-Clause
// Pairing estimated poses with ground truth at the estimate's timestamps.
#pragma once

#include <cstdint>
#include <vector>

#include "vkvio/core/se3.hpp"
#include "vkvio/io/trajectory_io.hpp"

namespace vkvio::eval {

/// Basalt's rule (its ATE): ground truth is not interpolated across gaps longer than 110 ms.
inline constexpr int64_t kDefaultMaxGroundTruthGapNs = 110'000'000;

/// Estimated poses with the ground truth at the same times, in estimate order.
struct AssociatedPoses {
  std::vector<int64_t> t_ns;
  std::vector<std::size_t> estimate_index;  ///< index of the pose in the estimated trajectory
  std::vector<SE3d> T_world_est;            ///< estimate, in its own world frame
  std::vector<SE3d> T_world_gt;             ///< ground truth, interpolated
  std::size_t skipped_outside = 0;          ///< estimates before the first or at/after the last GT sample
  std::size_t skipped_gap = 0;              ///< estimates inside a GT gap longer than the limit

  [[nodiscard]] std::size_t size() const { return t_ns.size(); }
};

/// Ground truth at time t between samples a (t_a ≤ t) and b (t < t_b): positions linear,
/// rotations slerp along the shorter arc.
[[nodiscard]] SE3d interpolate_pose(const io::StampedPose& a, const io::StampedPose& b, int64_t t_ns);

/// For each estimate at t, finds GT samples j, j+1 with t_j ≤ t < t_{j+1} and interpolates; skips
/// estimates before all GT, at or after the last GT sample, or where t_{j+1} − t_j > max_gap_ns
/// (Basalt's association). Trajectories whose time base is the frame index (KITTI without times)
/// are paired by equal index instead. Throws vkvio::Error when either trajectory is not strictly
/// increasing in time or when the time bases differ.
[[nodiscard]] AssociatedPoses associate(const io::Trajectory& estimate, const io::Trajectory& ground_truth,
                                        int64_t max_gap_ns = kDefaultMaxGroundTruthGapNs);

}  // namespace vkvio::eval
