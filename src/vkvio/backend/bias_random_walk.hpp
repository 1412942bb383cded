// SPDX-License-Identifier: BSD-3-Clause
// The bias random-walk factor between two consecutive frame states.
#pragma once

#include <Eigen/Core>

#include "vkvio/backend/imu_state.hpp"

namespace vkvio::backend {

/// Per-axis whitening weights 1/(σ_b·√Δt) of (gyro, accel) bias differences over `dt_s` seconds,
/// σ_b being the continuous-time random-walk std (gyro_bias_std in rad/s²/√Hz, accel_bias_std in
/// m/s³/√Hz), i.e. a variance σ_b²·Δt.
Eigen::Matrix<double, 6, 1> bias_random_walk_weights(double dt_s, const Eigen::Vector3d& gyro_bias_std,
                                                     const Eigen::Vector3d& accel_bias_std);

/// Whitened residual W·(b_g,0 − b_g,1, b_a,0 − b_a,1) at the current values; the Jacobians w.r.t.
/// the 15-D tangents of both states are ±W on the bias columns when non-null.
Eigen::Matrix<double, 6, 1> bias_random_walk_residual(const ImuState<double>& state0, const ImuState<double>& state1,
                                                      double dt_s, const Eigen::Vector3d& gyro_bias_std,
                                                      const Eigen::Vector3d& accel_bias_std,
                                                      Eigen::Matrix<double, 6, 15>* d_r_d_state0 = nullptr,
                                                      Eigen::Matrix<double, 6, 15>* d_r_d_state1 = nullptr);

}  // namespace vkvio::backend
