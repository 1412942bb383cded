// SPDX-License-Identifier: BSD-3-Clause
// The IMU a rig on a pose spline would measure: gyro = ω_body + b_g + n_g, accel =
// R_world_bodyᵀ(a_world − g) + b_a + n_a, with white noise and bias random walks from the
// calibration's densities (Basalt's fields: per sample σ = density·√rate for the noise, density/√rate
// for the walk), then mapped through the inverse of the calibration's scale/misalignment so that
// the reader's calibrate_*() gives back the true value plus the bias change and the noise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/sim/pose_spline.hpp"

namespace vkvio::sim {

inline const Eigen::Vector3d kGravityWorld(0.0, 0.0, -9.81);

struct SynthesisedImu {
  std::vector<ImuSample> samples;          ///< raw, as the sensor would write them
  std::vector<Eigen::Vector3d> gyro_bias;  ///< true bias at each sample (calibration's included)
  std::vector<Eigen::Vector3d> accel_bias;
};

struct ImuSynthesisOptions {
  double rate_hz = 200.0;
  bool noise = true;  ///< white noise and bias walks; off: exact values and constant bias
  uint64_t seed = 1;
};

/// Samples at t_begin + k/rate (ns, rounded) up to t_end, inside the spline's span.
SynthesisedImu synthesise_imu(const PoseSpline& spline, const camera::ImuCalibration& calibration, int64_t t_begin_ns,
                              int64_t t_end_ns, const ImuSynthesisOptions& options);

}  // namespace vkvio::sim
