// SPDX-License-Identifier: BSD-3-Clause
// The inertial factor between two consecutive frame states: the whitened preintegration residual
// stacked with the bias random walk, as 15 rows over the two 15-D state tangents.
#pragma once

#include <Eigen/Core>

#include "vkvio/backend/imu_preintegration.hpp"
#include "vkvio/backend/window_state.hpp"

namespace vkvio::backend {

struct BiasRandomWalk {
  Eigen::Vector3d gyro_bias_std = Eigen::Vector3d::Constant(0.0001);  ///< rad/s²/√Hz
  Eigen::Vector3d accel_bias_std = Eigen::Vector3d::Constant(0.001);  ///< m/s³/√Hz
};

template <typename Scalar>
struct ImuBlockLinearization {
  Eigen::Matrix<Scalar, 15, 30> J;  ///< whitened, columns [state0 | state1]
  Eigen::Matrix<Scalar, 15, 1> r;   ///< whitened, at the current estimate
};

/// Jacobians at the states' linearisation points (first-estimate), residual at their current values.
template <typename Scalar>
ImuBlockLinearization<Scalar> linearize_imu_block(const ImuPreintegration& preint,
                                                  const Eigen::Matrix<double, 9, 9>& sqrt_info,
                                                  const StateVar<Scalar>& s0, const StateVar<Scalar>& s1,
                                                  const Eigen::Vector3d& gravity_world, const BiasRandomWalk& walk);

/// ½|whitened residual|² at the current values.
template <typename Scalar>
double imu_block_cost(const ImuPreintegration& preint, const Eigen::Matrix<double, 9, 9>& sqrt_info,
                      const StateVar<Scalar>& s0, const StateVar<Scalar>& s1, const Eigen::Vector3d& gravity_world,
                      const BiasRandomWalk& walk);

}  // namespace vkvio::backend
