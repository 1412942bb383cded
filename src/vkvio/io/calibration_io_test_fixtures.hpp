// SPDX-License-Identifier: BSD-3-Clause
// The calibration reader tests' fixture (a fresh folder per test) and their comparison of two
// calibrations field by field.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_data.hpp"
#include "vkvio/camera/calibration.hpp"

namespace vkvio::io::test_fixtures {

class CalibrationIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = vkvio::test::make_temp_dir(std::string("calib_io_") + info->name());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

/// Every field equal (the rotations to 1e-15: normalising may move a quaternion's last bit).
inline void expect_same_calibration(const camera::Calibration& a, const camera::Calibration& b,
                                    const std::string& what) {
  ASSERT_EQ(a.num_cameras(), b.num_cameras()) << what;
  for (std::size_t i = 0; i < a.num_cameras(); ++i) {
    EXPECT_EQ(a.cameras[i].type(), b.cameras[i].type()) << what;
    EXPECT_EQ(a.cameras[i].params(), b.cameras[i].params()) << what;
    EXPECT_EQ(a.cameras[i].rpmax(), b.cameras[i].rpmax()) << what;
    EXPECT_EQ(a.resolution[i], b.resolution[i]) << what;
    EXPECT_EQ(a.T_imu_cam[i].translation(), b.T_imu_cam[i].translation()) << what;
    // Normalising an already normalised quaternion may move its last bit.
    EXPECT_LT((a.T_imu_cam[i].unit_quaternion().coeffs() - b.T_imu_cam[i].unit_quaternion().coeffs()).norm(), 1e-15)
        << what;
  }
  EXPECT_EQ(a.imu.calib_accel_bias, b.imu.calib_accel_bias) << what;
  EXPECT_EQ(a.imu.calib_gyro_bias, b.imu.calib_gyro_bias) << what;
  EXPECT_EQ(a.imu.imu_update_rate_hz, b.imu.imu_update_rate_hz) << what;
  EXPECT_EQ(a.imu.accel_noise_std, b.imu.accel_noise_std) << what;
  EXPECT_EQ(a.imu.gyro_noise_std, b.imu.gyro_noise_std) << what;
  EXPECT_EQ(a.imu.accel_bias_std, b.imu.accel_bias_std) << what;
  EXPECT_EQ(a.imu.gyro_bias_std, b.imu.gyro_bias_std) << what;
  EXPECT_EQ(a.cam_time_offset_ns, b.cam_time_offset_ns) << what;
}

}  // namespace vkvio::io::test_fixtures
