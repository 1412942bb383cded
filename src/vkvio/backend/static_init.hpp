// SPDX-License-Identifier: BSD-3-Clause
// Basalt's static initialisation: the first frame state is at rest at the origin,
// with roll and pitch from one accelerometer sample and whatever yaw that gives.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "vkvio/backend/imu_state.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/so3.hpp"

namespace vkvio::backend {

/// R_world_imu = the minimal rotation taking the direction of the (calibrated) specific force
/// onto world +Z: at rest the accelerometer measures −g = (0, 0, 9.81) in the world. Throws
/// vkvio::Error if the vector is zero or not finite.
SO3d gravity_aligned_orientation(const Eigen::Vector3d& accel_calibrated_m_s2);

/// The first state at frame time `t_frame_ns`: orientation from the first raw sample with
/// t ≥ t_frame_ns (after the static calibration), position and velocity zero, the given biases.
/// Nothing when no such sample exists yet.
std::optional<ImuState<double>> static_initial_state(const std::vector<ImuSample>& raw_samples, int64_t t_frame_ns,
                                                     const camera::ImuCalibration& calib,
                                                     const Eigen::Vector3d& bias_gyro = Eigen::Vector3d::Zero(),
                                                     const Eigen::Vector3d& bias_accel = Eigen::Vector3d::Zero());

}  // namespace vkvio::backend
