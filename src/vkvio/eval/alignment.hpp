// SPDX-License-Identifier: BSD-3-Clause
// Aligning an estimated trajectory to ground truth before measuring absolute error.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "vkvio/core/se3.hpp"

namespace vkvio::eval {

enum class AlignmentMode {
  Se3,   ///< rotation + translation (the paper and Basalt's ATE)
  Sim3,  ///< rotation + translation + scale (monocular-style evaluation)
  None,  ///< the estimate's world frame is taken as the ground truth's
};

[[nodiscard]] std::string_view to_string(AlignmentMode mode);
/// Parses "se3", "sim3" or "none"; throws vkvio::Error naming the accepted values.
[[nodiscard]] AlignmentMode parse_alignment_mode(std::string_view name);

/// p_gt ≈ scale · (R_gt_est · p_est) + t_gt_est.
struct Alignment {
  AlignmentMode mode = AlignmentMode::None;
  SE3d T_gt_est;
  double scale = 1.0;

  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& p_est) const {
    return scale * (T_gt_est.so3() * p_est) + T_gt_est.translation();
  }
};

/// Least-squares alignment of corresponding points (Umeyama 1991: SVD of the cross-covariance of
/// the mean-centred sets, with the reflection fix so the result is a rotation, never a mirror).
/// Throws vkvio::Error when there are fewer than 2 pairs (se3/sim3), or for sim3 when the
/// estimate's points all coincide (no scale is defined).
[[nodiscard]] Alignment align_points(const std::vector<Eigen::Vector3d>& p_est,
                                     const std::vector<Eigen::Vector3d>& p_gt, AlignmentMode mode);

}  // namespace vkvio::eval
