// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::camera {

/// Static IMU calibration and noise.
struct ImuCalibration {
  /// 9 numbers: bias (0-2), lower-triangular scale/misalignment M (col 0 = 3-5, M11 = 6, M21 = 7, M22 = 8).
  Eigen::Matrix<double, 9, 1> calib_accel_bias = Eigen::Matrix<double, 9, 1>::Zero();
  /// 12 numbers: bias (0-2), full M with columns 3-5, 6-8, 9-11.
  Eigen::Matrix<double, 12, 1> calib_gyro_bias = Eigen::Matrix<double, 12, 1>::Zero();
  double imu_update_rate_hz = 200.0;
  Eigen::Vector3d accel_noise_std = Eigen::Vector3d::Constant(0.016);    ///< m/s²/√Hz
  Eigen::Vector3d gyro_noise_std = Eigen::Vector3d::Constant(0.000282);  ///< rad/s/√Hz
  Eigen::Vector3d accel_bias_std = Eigen::Vector3d::Constant(0.001);     ///< m/s³/√Hz
  Eigen::Vector3d gyro_bias_std = Eigen::Vector3d::Constant(0.0001);     ///< rad/s²/√Hz

  /// calibrated = raw + M·raw − b
  [[nodiscard]] Eigen::Vector3d calibrate_accel(const Eigen::Vector3d& raw_m_s2) const;
  [[nodiscard]] Eigen::Vector3d calibrate_gyro(const Eigen::Vector3d& raw_rad_s) const;
};

/// A rig: N cameras with their poses in the IMU frame, plus the IMU.
struct Calibration {
  std::vector<SE3d> T_imu_cam;  ///< p_imu = T_imu_cam[i] * p_cam_i
  std::vector<CameraModel<double>> cameras;
  std::vector<Eigen::Vector2i> resolution;  ///< [width, height] per camera, pixels
  ImuCalibration imu;
  int64_t cam_time_offset_ns = 0;  ///< read and kept; not applied (as Basalt)

  [[nodiscard]] std::size_t num_cameras() const { return cameras.size(); }
};

}  // namespace vkvio::camera
