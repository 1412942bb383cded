// SPDX-License-Identifier: BSD-3-Clause
// A uniform cubic B-spline of poses (positions as an ordinary B-spline, rotations as a cumulative
// B-spline on SO(3)): C2, so the angular velocity and acceleration the IMU is made from are
// continuous, and exactly differentiable, so the IMU agrees with the images to rounding.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/core/se3.hpp"

namespace vkvio::sim {

struct SplineState {
  SE3d T_world_body;
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();     ///< m/s
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();     ///< m/s², without gravity
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  ///< rad/s, in the body frame
};

class PoseSpline {
 public:
  /// Control pose k sits at t0_ns + k·dt_ns. Needs at least 4 control poses.
  PoseSpline(int64_t t0_ns, int64_t dt_ns, std::vector<SE3d> control);

  /// The span where the spline is defined: [t0 + dt, t0 + (N−2)·dt].
  [[nodiscard]] int64_t first_knot_ns() const { return t0_ns_; }
  [[nodiscard]] int64_t begin_ns() const { return t0_ns_ + dt_ns_; }
  [[nodiscard]] int64_t end_ns() const { return t0_ns_ + static_cast<int64_t>(control_.size() - 2) * dt_ns_; }
  [[nodiscard]] SplineState evaluate(int64_t t_ns) const;

 private:
  int64_t t0_ns_, dt_ns_;
  std::vector<SE3d> control_;
  std::vector<Eigen::Vector3d> log_increments_;  ///< Log(R_{k-1}ᵀ R_k), index k (0 unused)
};

}  // namespace vkvio::sim
