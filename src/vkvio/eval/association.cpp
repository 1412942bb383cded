// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/association.hpp"

#include <algorithm>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

void check_increasing(const io::Trajectory& trajectory, const char* name) {
  for (std::size_t i = 1; i < trajectory.poses.size(); ++i) {
    if (trajectory.poses[i].t_ns <= trajectory.poses[i - 1].t_ns) {
      throw make_error("{} trajectory: pose {} has t_ns {} <= previous {} (poses must be in strictly increasing time)",
                       name, i, trajectory.poses[i].t_ns, trajectory.poses[i - 1].t_ns);
    }
  }
}

}  // namespace

SE3d interpolate_pose(const io::StampedPose& a, const io::StampedPose& b, int64_t t_ns) {
  VKVIO_ENSURE(a.t_ns < b.t_ns && a.t_ns <= t_ns && t_ns <= b.t_ns, "t_ns {} not in [{}, {}]", t_ns, a.t_ns, b.t_ns);
  // Differences in int64 first: epoch nanoseconds as doubles would lose ~100 ns.
  const double alpha = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const Eigen::Vector3d p = (1.0 - alpha) * a.T_world_body.translation() + alpha * b.T_world_body.translation();
  // Eigen's slerp takes the shorter arc (it flips the sign of q_b when the dot product is negative).
  const Eigen::Quaterniond q =
      a.T_world_body.so3().unit_quaternion().slerp(alpha, b.T_world_body.so3().unit_quaternion());
  return SE3d(SO3d(q), p);
}

AssociatedPoses associate(const io::Trajectory& estimate, const io::Trajectory& ground_truth, int64_t max_gap_ns) {
  check_increasing(estimate, "estimated");
  check_increasing(ground_truth, "ground-truth");
  if (estimate.time_base != ground_truth.time_base) {
    throw make_error(
        "cannot associate a trajectory timed by frame index (KITTI without a times file) with a timed one; "
        "give both or neither a times file");
  }
  AssociatedPoses out;
  const auto& gt = ground_truth.poses;
  const auto by_time = [](const io::StampedPose& p, int64_t t) { return p.t_ns < t; };

  for (std::size_t i = 0; i < estimate.poses.size(); ++i) {
    const io::StampedPose& est = estimate.poses[i];
    SE3d T_world_gt;
    if (estimate.time_base == io::TrajectoryTimeBase::FrameIndex) {
      const auto it = std::lower_bound(gt.begin(), gt.end(), est.t_ns, by_time);
      if (it == gt.end() || it->t_ns != est.t_ns) {
        ++out.skipped_outside;
        continue;
      }
      T_world_gt = it->T_world_body;
    } else {
      // First GT sample strictly after t; the one before it is j with t_j ≤ t.
      const auto after = std::upper_bound(gt.begin(), gt.end(), est.t_ns,
                                          [](int64_t t, const io::StampedPose& p) { return t < p.t_ns; });
      if (after == gt.begin() || after == gt.end()) {
        ++out.skipped_outside;
        continue;
      }
      const auto before = std::prev(after);
      if (after->t_ns - before->t_ns > max_gap_ns) {
        ++out.skipped_gap;
        continue;
      }
      T_world_gt = interpolate_pose(*before, *after, est.t_ns);
    }
    out.t_ns.push_back(est.t_ns);
    out.estimate_index.push_back(i);
    out.T_world_est.push_back(est.T_world_body);
    out.T_world_gt.push_back(T_world_gt);
  }
  return out;
}

}  // namespace vkvio::eval
