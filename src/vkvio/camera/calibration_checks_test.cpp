// SPDX-License-Identifier: BSD-3-Clause
// Calibrations that parse but cannot be right: each check on a stereo rig changed in one value.
#include "vkvio/camera/calibration_checks.hpp"

#include <gtest/gtest.h>

namespace vkvio::camera {
namespace {

/// EuRoC-like stereo rig: double sphere, 752×480, 0.11 m baseline.
Calibration euroc_like() {
  Calibration calib;
  for (int i = 0; i < 2; ++i) {
    Eigen::VectorXd p(6);
    p << 349.7, 348.7, 365.9, 249.3, -0.24, 0.57;
    calib.cameras.emplace_back(CameraType::DoubleSphere, p);
    calib.T_imu_cam.emplace_back(SO3d(), Eigen::Vector3d(-0.02 + 0.11 * i, -0.06, 0.0));
    calib.resolution.emplace_back(752, 480);
  }
  return calib;
}

InputFindings check(const Calibration& calib) {
  InputFindings out;
  check_calibration(calib, "calib.json", out);
  return out;
}

std::string all(const InputFindings& f) {
  std::string s;
  for (const auto& i : f.items()) s += i.message + "\n";
  return s;
}

#define EXPECT_ONE_ERROR(findings, fragment, forcible)                             \
  do {                                                                             \
    const InputFindings f_ = (findings);                                           \
    ASSERT_EQ(f_.errors().size(), 1u) << all(f_);                                  \
    EXPECT_NE(f_.errors()[0].find(fragment), std::string::npos) << f_.errors()[0]; \
    EXPECT_EQ(f_.errors(/*force=*/true).empty(), (forcible)) << f_.errors()[0];    \
    EXPECT_EQ(f_.errors()[0].find('\n'), std::string::npos);                       \
  } while (false)

TEST(CalibrationChecks, AGoodRigHasNoFindings) { EXPECT_TRUE(check(euroc_like()).empty()) << all(check(euroc_like())); }

TEST(CalibrationChecks, BothCamerasAtOnePoseIsAForcibleError) {
  Calibration calib = euroc_like();
  calib.T_imu_cam[1] = calib.T_imu_cam[0];
  EXPECT_ONE_ERROR(check(calib), "calib.json: value0.T_imu_cam[0] and [1] put cameras 0 and 1 at one optical centre",
                   true);
}

TEST(CalibrationChecks, OneCentreLookingOppositeWaysIsFine) {
  // A back-to-back pair (non-overlapping rig) shares no view: nothing to triangulate across anyway.
  Calibration calib = euroc_like();
  calib.T_imu_cam[1] = SE3d(SO3d::exp(Eigen::Vector3d(0, M_PI, 0)), calib.T_imu_cam[0].translation());
  EXPECT_TRUE(check(calib).empty()) << all(check(calib));
}

TEST(CalibrationChecks, PrincipalPointOutsideTheImageIsAForcibleError) {
  Calibration calib = euroc_like();
  Eigen::VectorXd p = calib.cameras[1].params();
  p[2] = 900;
  calib.cameras[1] = CameraModel<double>(CameraType::DoubleSphere, p);
  EXPECT_ONE_ERROR(check(calib),
                   "calib.json: value0.intrinsics[1].intrinsics: principal point (cx, cy) = (900, 249.3) is outside "
                   "the 752x480 image",
                   true);
}

TEST(CalibrationChecks, FocalLengthNotPositiveIsAnError) {
  Calibration calib = euroc_like();
  Eigen::VectorXd p = calib.cameras[0].params();
  p[1] = -348.7;
  calib.cameras[0] = CameraModel<double>(CameraType::DoubleSphere, p);
  EXPECT_ONE_ERROR(check(calib), "value0.intrinsics[0].intrinsics: fx = 349.7, fy = -348.7: focal lengths must be > 0",
                   false);
}

TEST(CalibrationChecks, ModelParametersOutOfRangeAreErrors) {
  Calibration calib = euroc_like();
  Eigen::VectorXd p = calib.cameras[0].params();
  p[5] = 1.5;
  calib.cameras[0] = CameraModel<double>(CameraType::DoubleSphere, p);
  EXPECT_ONE_ERROR(check(calib), "value0.intrinsics[0].intrinsics.alpha = 1.5 is outside [0, 1]", false);
}

TEST(CalibrationChecks, ZeroNoiseDensityIsAnError) {
  Calibration calib = euroc_like();
  calib.imu.accel_noise_std.setZero();
  EXPECT_ONE_ERROR(check(calib), "calib.json: value0.accel_noise_std = [0, 0, 0] m/s²/√Hz: noise densities must be > 0",
                   false);
  calib = euroc_like();
  calib.imu.gyro_bias_std.y() = -1e-4;
  EXPECT_ONE_ERROR(check(calib), "value0.gyro_bias_std", false);
}

TEST(CalibrationChecks, ImuRateNotPositiveIsAnError) {
  Calibration calib = euroc_like();
  calib.imu.imu_update_rate_hz = 0;
  EXPECT_ONE_ERROR(check(calib), "calib.json: value0.imu_update_rate = 0 Hz must be > 0", false);
}

TEST(CalibrationChecks, ACameraFarFromTheImuIsMillimetres) {
  Calibration calib = euroc_like();
  calib.T_imu_cam[1] = SE3d(SO3d(), Eigen::Vector3d(90, -60, 0));
  EXPECT_ONE_ERROR(check(calib), "value0.T_imu_cam[1]: camera 108.167 m from the IMU", true);
}

TEST(CalibrationChecks, AHugeImuBiasIsAForcibleError) {
  Calibration calib = euroc_like();
  calib.imu.calib_accel_bias[2] = 9.81;
  EXPECT_ONE_ERROR(check(calib), "value0.calib_accel_bias bias |b| = 9.810 m/s²", true);
}

TEST(CalibrationChecks, ANonZeroTimeOffsetWarnsItIsNotApplied) {
  Calibration calib = euroc_like();
  calib.cam_time_offset_ns = 1000;
  const InputFindings f = check(calib);
  EXPECT_TRUE(f.errors().empty());
  ASSERT_EQ(f.warnings().size(), 1u);
  EXPECT_NE(f.warnings()[0].find("value0.cam_time_offset_ns = 1000 is read but not applied"), std::string::npos);
}

TEST(CalibrationChecks, ZeroResolutionIsAnError) {
  Calibration calib = euroc_like();
  calib.resolution[0] = {0, 480};
  EXPECT_ONE_ERROR(check(calib), "value0.resolution[0] = [0, 480] is not an image size", false);
}

}  // namespace
}  // namespace vkvio::camera
