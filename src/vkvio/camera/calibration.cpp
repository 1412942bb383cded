// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/camera/calibration.hpp"

namespace vkvio::camera {

Eigen::Vector3d ImuCalibration::calibrate_accel(const Eigen::Vector3d& raw_m_s2) const {
  const auto& p = calib_accel_bias;
  // Lower-triangular: 6 numbers, because the accelerometer frame defines the IMU frame's axes up to
  // a rotation that the camera extrinsics absorb.
  Eigen::Matrix3d M;
  M << p[3], 0.0, 0.0,  //
      p[4], p[6], 0.0,  //
      p[5], p[7], p[8];
  return raw_m_s2 + M * raw_m_s2 - p.head<3>();
}

Eigen::Vector3d ImuCalibration::calibrate_gyro(const Eigen::Vector3d& raw_rad_s) const {
  const auto& p = calib_gyro_bias;
  Eigen::Matrix3d M;
  M.col(0) = p.segment<3>(3);
  M.col(1) = p.segment<3>(6);
  M.col(2) = p.segment<3>(9);
  return raw_rad_s + M * raw_rad_s - p.head<3>();
}

}  // namespace vkvio::camera
