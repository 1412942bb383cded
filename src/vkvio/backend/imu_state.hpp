// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

/// Full 15-DoF frame state. Tangent order: p (0-2), R (3-5, left/world perturbation
/// R ← Exp(δφ)·R), v (6-8), gyro bias (9-11), accel bias (12-14).
template <typename Scalar>
struct ImuState {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vec15 = Eigen::Matrix<Scalar, 15, 1>;

  int64_t t_ns = 0;
  SE3<Scalar> T_world_imu;
  Vec3 v_world_imu = Vec3::Zero();
  Vec3 bias_gyro = Vec3::Zero();
  Vec3 bias_accel = Vec3::Zero();

  /// Applies a tangent increment with the spec's update rules.
  void apply_increment(const Vec15& inc) {
    T_world_imu.translation() += inc.template segment<3>(0);
    T_world_imu.so3() = SO3<Scalar>::exp(inc.template segment<3>(3)) * T_world_imu.so3();
    v_world_imu += inc.template segment<3>(6);
    bias_gyro += inc.template segment<3>(9);
    bias_accel += inc.template segment<3>(12);
  }
};

}  // namespace vkvio::backend
