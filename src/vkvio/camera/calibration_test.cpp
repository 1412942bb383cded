// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/camera/calibration.hpp"

#include <gtest/gtest.h>

namespace vkvio::camera {
namespace {

TEST(ImuCalibration, DefaultsAreBasaltsCodeDefaults) {
  const ImuCalibration imu;
  EXPECT_EQ(imu.imu_update_rate_hz, 200.0);
  EXPECT_EQ(imu.accel_noise_std, Eigen::Vector3d::Constant(0.016));
  EXPECT_EQ(imu.gyro_noise_std, Eigen::Vector3d::Constant(0.000282));
  EXPECT_EQ(imu.accel_bias_std, Eigen::Vector3d::Constant(0.001));
  EXPECT_EQ(imu.gyro_bias_std, Eigen::Vector3d::Constant(0.0001));
  const Eigen::Vector3d raw(0.1, -9.7, 0.3);
  EXPECT_EQ(imu.calibrate_accel(raw), raw);
  EXPECT_EQ(imu.calibrate_gyro(raw), raw);
}

TEST(ImuCalibration, EurocBiasIsSubtracted) {
  // basalt_euroc_ds_calib.json: bias only, M = 0.
  ImuCalibration imu;
  imu.calib_accel_bias.head<3>() << -0.003025405479279035, 0.1200005286487319, 0.06708820471592454;
  imu.calib_gyro_bias.head<3>() << -0.002186848441668376, 0.020427823167917036, 0.07668367023977922;
  const Eigen::Vector3d raw(9.0, 0.5, -2.0);
  EXPECT_LT((imu.calibrate_accel(raw) - (raw - imu.calib_accel_bias.head<3>())).norm(), 1e-15);
  EXPECT_LT((imu.calibrate_gyro(raw) - (raw - imu.calib_gyro_bias.head<3>())).norm(), 1e-15);
}

TEST(ImuCalibration, AccelMatrixIsLowerTriangularFromParams3To8) {
  ImuCalibration imu;
  imu.calib_accel_bias << 1, 2, 3, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  // M = [[0.1, 0, 0], [0.2, 0.4, 0], [0.3, 0.5, 0.6]]
  const Eigen::Vector3d raw(1, 10, 100);
  const Eigen::Vector3d expected(1 + 0.1 - 1, 10 + (0.2 + 4) - 2, 100 + (0.3 + 5 + 60) - 3);
  EXPECT_LT((imu.calibrate_accel(raw) - expected).norm(), 1e-12);
}

TEST(ImuCalibration, GyroMatrixColumnsAreParams3To11) {
  ImuCalibration imu;
  imu.calib_gyro_bias << 1, 2, 3, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9;
  // M columns (0.1 0.2 0.3), (0.4 0.5 0.6), (0.7 0.8 0.9)
  const Eigen::Vector3d raw(1, 10, 100);
  const Eigen::Vector3d m_raw(0.1 + 4 + 70, 0.2 + 5 + 80, 0.3 + 6 + 90);
  EXPECT_LT((imu.calibrate_gyro(raw) - (raw + m_raw - Eigen::Vector3d(1, 2, 3))).norm(), 1e-12);
}

TEST(Calibration, CountsCameras) {
  Calibration calib;
  EXPECT_EQ(calib.num_cameras(), 0u);
  calib.cameras.resize(3);
  EXPECT_EQ(calib.num_cameras(), 3u);
}

}  // namespace
}  // namespace vkvio::camera
