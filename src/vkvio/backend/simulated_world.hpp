// SPDX-License-Identifier: BSD-3-Clause
// A synthetic landmark world for testing and benchmarking the estimator without images: a smooth
// loop trajectory that starts at rest, random 3-D points around it, their noisy projections into
// a stereo pinhole rig (frontend-like track ids), and a synthetic IMU with constant biases.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

struct SimulatedWorldConfig {
  double duration_s = 24.0;
  double frame_rate_hz = 20.0;
  double imu_rate_hz = 200.0;
  double loop_radius_m = 1.5;  ///< horizontal circle, one turn per loop_period_s
  double loop_period_s = 20.0;
  double ramp_s = 2.0;    ///< smooth start from rest (static initialisation needs it)
  int num_points = 1500;  ///< in a room around the loop
  double pixel_noise_std_px = 0.5;
  bool side_camera = false;       ///< a third camera looking sideways (no overlap with the pair)
  double outlier_fraction = 0.0;  ///< observations moved by outlier_offset_px (bad tracks)
  double outlier_offset_px = 15.0;
  bool imu_noise = true;  ///< white noise with the calibration's densities
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d(0.002, -0.001, 0.0015);
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d(0.03, -0.02, 0.04);
  unsigned seed = 42;
};

struct SimulatedWorld {
  camera::Calibration calib;   ///< 2 pinhole cameras 0.11 m apart (+ side camera), 752×480
  std::vector<ImuSample> imu;  ///< raw samples (the static calibration is identity)
  std::vector<FrameObservations> frames;
  std::vector<SE3d> T_world_imu_true;  ///< per frame
  std::vector<Eigen::Vector3d> points_world;
};

SimulatedWorld make_simulated_world(const SimulatedWorldConfig& config);

/// Position RMSE (m, SE(3)-aligned) of a fresh estimator run over the world, the IMU fed up to and
/// one sample past each frame (as a live IMU is ahead of the camera).
double simulated_run_ate_m(const SimulatedWorld& world, const BackendConfig& config);

}  // namespace vkvio::backend
