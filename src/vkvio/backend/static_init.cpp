// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/static_init.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "vkvio/backend/imu_preintegration.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::backend {

SO3d gravity_aligned_orientation(const Eigen::Vector3d& accel_calibrated_m_s2) {
  if (!accel_calibrated_m_s2.allFinite() || accel_calibrated_m_s2.squaredNorm() == 0.0) {
    throw make_error("static initialisation: accelerometer sample ({}, {}, {}) m/s² has no direction",
                     accel_calibrated_m_s2.x(), accel_calibrated_m_s2.y(), accel_calibrated_m_s2.z());
  }
  // FromTwoVectors is the rotation about a × e_z by the angle between them, i.e. the minimal one;
  // it also handles a pointing straight down (any axis ⟂ a then).
  return SO3d(Eigen::Quaterniond::FromTwoVectors(accel_calibrated_m_s2, Eigen::Vector3d::UnitZ()));
}

std::optional<ImuState<double>> static_initial_state(const std::vector<ImuSample>& raw_samples, int64_t t_frame_ns,
                                                     const camera::ImuCalibration& calib,
                                                     const Eigen::Vector3d& bias_gyro,
                                                     const Eigen::Vector3d& bias_accel) {
  const auto it = std::lower_bound(raw_samples.begin(), raw_samples.end(), t_frame_ns,
                                   [](const ImuSample& s, int64_t t) { return s.t_ns < t; });
  if (it == raw_samples.end()) return std::nullopt;
  const ImuSample sample = calibrate_sample(calib, *it);
  ImuState<double> state;
  state.t_ns = t_frame_ns;
  state.T_world_imu = SE3d(gravity_aligned_orientation(sample.accel_m_s2), Eigen::Vector3d::Zero());
  state.bias_gyro = bias_gyro;
  state.bias_accel = bias_accel;
  return state;
}

}  // namespace vkvio::backend
