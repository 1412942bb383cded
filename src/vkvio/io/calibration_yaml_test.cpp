// SPDX-License-Identifier: BSD-3-Clause
// The calibration reader on EuRoC sensor.yaml folders and Kalibr camchain/IMU YAML: the real EuRoC
// files, camera poses relative to the IMU, the models each names, each error naming file and field.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "calibration_io_test_fixtures.hpp"
#include "io_test_fixtures.hpp"
#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"

namespace vkvio::io {
namespace {

namespace fs = std::filesystem;
using namespace test_fixtures;
using camera::CameraType;
using test::error_of;

// --- EuRoC sensor.yaml ---------------------------------------------------------------------------

TEST_F(CalibrationIoTest, EurocSensorYamlFiles) {
  const fs::path root = vkvio::test::real_euroc_dir();
  EXPECT_EQ(detect_calibration_format(root), CalibrationFormat::Euroc);
  EXPECT_EQ(detect_calibration_format(root / "mav0"), CalibrationFormat::Euroc);
  const auto calib = load_calibration(root);
  expect_same_calibration(calib, load_calibration(root / "mav0"), "root vs mav0");
  expect_same_calibration(calib, load_calibration(root / "mav0" / "cam1" / "sensor.yaml"), "root vs cam1/sensor.yaml");
  ASSERT_EQ(calib.num_cameras(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(calib.cameras[i].type(), CameraType::PinholeRadtan8);
    EXPECT_EQ(calib.resolution[i], Eigen::Vector2i(752, 480));
    EXPECT_EQ(calib.cameras[i].params().tail<4>(), Eigen::Vector4d::Zero());  // k3..k6
  }
  const auto& p0 = calib.cameras[0].params();
  EXPECT_EQ(p0.head<8>(), (Eigen::Matrix<double, 8, 1>() << 458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907,
                           0.00019359, 1.76187114e-05)
                              .finished());
  EXPECT_EQ(calib.cameras[1].params()[7], -3.55590700e-05);
  // T_BS of cam0 (the IMU's T_BS is the identity, so T_imu_cam = T_BS).
  Eigen::Matrix4d T_BS;
  T_BS << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0, 0, 0, 1;
  EXPECT_LT((calib.T_imu_cam[0].matrix() - T_BS).cwiseAbs().maxCoeff(), 1e-9);
  // IMU: ADIS16448 noise densities from imu0/sensor.yaml.
  EXPECT_EQ(calib.imu.imu_update_rate_hz, 200.0);
  EXPECT_EQ(calib.imu.gyro_noise_std, Eigen::Vector3d::Constant(1.6968e-04));
  EXPECT_EQ(calib.imu.gyro_bias_std, Eigen::Vector3d::Constant(1.9393e-05));
  EXPECT_EQ(calib.imu.accel_noise_std, Eigen::Vector3d::Constant(2.0000e-3));
  EXPECT_EQ(calib.imu.accel_bias_std, Eigen::Vector3d::Constant(3.0000e-3));
  // Same rig as Basalt's DS calibration: the camera positions agree to a few mm.
  const auto ds = load_calibration(vkvio::test::repo_data_dir() / "calib" / "basalt_euroc_ds_calib.json");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((calib.T_imu_cam[i].translation() - ds.T_imu_cam[i].translation()).norm(), 0.01);
    EXPECT_LT((calib.T_imu_cam[i].so3().inverse() * ds.T_imu_cam[i].so3()).log().norm(), 0.01);  // rad
  }
}

const char* kEurocImuYaml = R"(%YAML:1.0
sensor_type: imu
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
rate_hz: 200
gyroscope_noise_density: 1.0e-04
gyroscope_random_walk: 2.0e-05
accelerometer_noise_density: 3.0e-3
accelerometer_random_walk: 4.0e-3
)";

std::string euroc_cam_yaml(const std::string& distortion_model, const std::string& t_bs_data) {
  return fmt::format(R"(%YAML:1.0
sensor_type: camera
T_BS:
  cols: 4
  rows: 4
  data: [{}]
rate_hz: 20
resolution: [640, 480]
camera_model: pinhole
intrinsics: [400.0, 401.0, 320.0, 240.0]
distortion_model: {}
distortion_coefficients: [0.1, -0.01, 0.001, 0.0001]
)",
                     t_bs_data, distortion_model);
}

constexpr const char* kIdentityData = "1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1";

TEST_F(CalibrationIoTest, EurocCameraPoseIsRelativeToTheImu) {
  write_text(dir_ / "mav0/imu0/sensor.yaml", kEurocImuYaml);
  write_text(dir_ / "mav0/cam0/sensor.yaml", euroc_cam_yaml("equidistant", kIdentityData));
  const auto calib = load_calibration(dir_);
  ASSERT_EQ(calib.num_cameras(), 1u);
  EXPECT_EQ(calib.cameras[0].type(), CameraType::KannalaBrandt4);
  EXPECT_EQ(calib.cameras[0].params()[7], 0.0001);
  // imu at x = 0.5 in the body, camera at the body origin: camera at x = −0.5 in the IMU frame.
  EXPECT_EQ(calib.T_imu_cam[0].translation(), Eigen::Vector3d(-0.5, 0, 0));
}

TEST_F(CalibrationIoTest, EurocErrorsNameFileAndField) {
  write_text(dir_ / "mav0/cam0/sensor.yaml", euroc_cam_yaml("radial-tangential", kIdentityData));
  EXPECT_EQ(error_of([&] { load_calibration(dir_); }),
            fmt::format("{}: missing (the IMU's calibration of this EuRoC folder)",
                        (dir_ / "mav0/imu0/sensor.yaml").string()));
  write_text(dir_ / "mav0/imu0/sensor.yaml", kEurocImuYaml);
  write_text(dir_ / "mav0/cam0/sensor.yaml", euroc_cam_yaml("fov", kIdentityData));
  const std::string cam0 = (dir_ / "mav0/cam0/sensor.yaml").string();
  EXPECT_EQ(
      error_of([&] { load_calibration(dir_); }),
      cam0 + ": distortion_model = \"fov\" is not supported (expected one of: radial-tangential, equidistant, none)");
  write_text(dir_ / "mav0/cam0/sensor.yaml", euroc_cam_yaml("none", "1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0"));
  EXPECT_EQ(error_of([&] { load_calibration(dir_); }), cam0 + ": T_BS.data has 12 entries (expected 16)");
  write_text(dir_ / "mav0/cam0/sensor.yaml", euroc_cam_yaml("none", "1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1"));
  EXPECT_EQ(error_of([&] { load_calibration(dir_); }),
            cam0 + ": T_BS is not a rigid transform (rotation off orthonormal by 3, det 2)");
}

// --- Kalibr --------------------------------------------------------------------------------------

const char* kKalibrCamchain = R"(cam0:
  T_cam_imu:
  - [0.0, -1.0, 0.0, 0.1]
  - [1.0, 0.0, 0.0, 0.2]
  - [0.0, 0.0, 1.0, 0.3]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [1]
  camera_model: pinhole
  distortion_coeffs: [-0.28, 0.07, 0.0002, 0.00002]
  distortion_model: radtan
  intrinsics: [458.6, 457.3, 367.2, 248.4]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
  timeshift_cam_imu: 0.0015
cam1:
  T_cam_imu:
  - [1.0, 0.0, 0.0, -0.11]
  - [0.0, 1.0, 0.0, 0.0]
  - [0.0, 0.0, 1.0, 0.0]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.24, 0.57, 349.8, 348.7, 365.9, 249.3]
  resolution: [752, 480]
cam2:
  T_cam_imu: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  camera_model: eucm
  distortion_model: none
  intrinsics: [0.59, 1.13, 460.8, 459.4, 365.9, 249.3]
  resolution: [752, 480]
cam3:
  T_cam_imu: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  camera_model: omni
  distortion_model: none
  intrinsics: [0.9, 700.0, 701.0, 320.0, 240.0]
  resolution: [640, 480]
cam4:
  T_cam_imu: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  camera_model: pinhole
  distortion_model: equidistant
  distortion_coeffs: [0.19, 0.04, -0.23, 0.09]
  intrinsics: [420.5, 420.7, 469.5, 479.1]
  resolution: [960, 960]
)";

const char* kKalibrImu = R"(imu0:
  T_i_b: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
  accelerometer_noise_density: 0.0028
  accelerometer_random_walk: 0.00086
  gyroscope_noise_density: 0.00016
  gyroscope_random_walk: 2.2e-05
  model: calibrated
  rostopic: /imu0
  update_rate: 400.0
)";

TEST_F(CalibrationIoTest, KalibrCamchainWithImuBeside) {
  write_text(dir_ / "camchain-imucam-seq.yaml", kKalibrCamchain);
  write_text(dir_ / "imu-seq.yaml", kKalibrImu);
  EXPECT_EQ(detect_calibration_format(dir_ / "camchain-imucam-seq.yaml"), CalibrationFormat::Kalibr);
  const auto calib = load_calibration(dir_ / "camchain-imucam-seq.yaml");
  ASSERT_EQ(calib.num_cameras(), 5u);
  EXPECT_EQ(calib.cameras[0].type(), CameraType::PinholeRadtan8);
  EXPECT_EQ(calib.cameras[0].params()[6], 0.0002);  // r1 → p1
  EXPECT_EQ(calib.cameras[1].type(), CameraType::DoubleSphere);
  EXPECT_EQ(calib.cameras[1].params(),
            (Eigen::Matrix<double, 6, 1>() << 349.8, 348.7, 365.9, 249.3, -0.24, 0.57).finished());
  EXPECT_EQ(calib.cameras[2].type(), CameraType::Eucm);
  EXPECT_EQ(calib.cameras[2].params()[5], 1.13);
  EXPECT_EQ(calib.cameras[3].type(), CameraType::Ucm);
  EXPECT_EQ(calib.cameras[4].type(), CameraType::KannalaBrandt4);
  EXPECT_EQ(calib.resolution[4], Eigen::Vector2i(960, 960));
  // T_imu_cam = T_cam_imu⁻¹: the camera's origin sits at −Rᵀt in the IMU frame.
  const Eigen::Vector3d t_cam0 = calib.T_imu_cam[0].translation();
  EXPECT_LT((t_cam0 - Eigen::Vector3d(-0.2, 0.1, -0.3)).norm(), 1e-15);
  EXPECT_LT((calib.T_imu_cam[1].translation() - Eigen::Vector3d(0.11, 0, 0)).norm(), 1e-15);
  EXPECT_EQ(calib.cam_time_offset_ns, 1'500'000);
  EXPECT_EQ(calib.imu.imu_update_rate_hz, 400.0);
  EXPECT_EQ(calib.imu.accel_noise_std, Eigen::Vector3d::Constant(0.0028));
  EXPECT_EQ(calib.imu.accel_bias_std, Eigen::Vector3d::Constant(0.00086));
  EXPECT_EQ(calib.imu.gyro_noise_std, Eigen::Vector3d::Constant(0.00016));
  EXPECT_EQ(calib.imu.gyro_bias_std, Eigen::Vector3d::Constant(2.2e-05));
}

TEST_F(CalibrationIoTest, KalibrOmniBecomesTheSameUnifiedProjection) {
  write_text(dir_ / "camchain.yaml", kKalibrCamchain);
  const auto calib = load_calibration(dir_ / "camchain.yaml");
  // Without an imu*.yaml beside it the IMU keeps Basalt's defaults.
  EXPECT_EQ(calib.imu.accel_noise_std, Eigen::Vector3d::Constant(0.016));
  const auto& ucm = calib.cameras[3];
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(1.0, 0.5, 0.2), Eigen::Vector3d(0.1, 0.1, -0.2)}) {
    // Mei: u = fu·x/(z + ξ‖p‖) + pu with ξ = 0.9, fu = 700, fv = 701, pu = 320, pv = 240.
    const double denom = p.z() + 0.9 * p.norm();
    const Eigen::Vector2d mei(700.0 * p.x() / denom + 320.0, 701.0 * p.y() / denom + 240.0);
    Eigen::Vector2d px;
    ASSERT_TRUE(ucm.project(p, px));
    EXPECT_LT((px - mei).norm(), 1e-9) << p.transpose();
  }
}

TEST_F(CalibrationIoTest, KalibrFlatImuYamlAndExplicitPath) {
  write_text(dir_ / "chain.yaml", kKalibrCamchain);
  write_text(dir_ / "my_imu.yaml",
             "rostopic: /imu0\nupdate_rate: 100.0\naccelerometer_noise_density: 0.01\naccelerometer_random_walk: 0.02\n"
             "gyroscope_noise_density: 0.03\ngyroscope_random_walk: 0.04\n");
  const auto calib = load_kalibr_calibration(dir_ / "chain.yaml", dir_ / "my_imu.yaml");
  EXPECT_EQ(calib.imu.imu_update_rate_hz, 100.0);
  EXPECT_EQ(calib.imu.gyro_bias_std, Eigen::Vector3d::Constant(0.04));
}

TEST_F(CalibrationIoTest, KalibrErrorsNameFileAndField) {
  const fs::path file = dir_ / "camchain.yaml";
  const std::string name = file.string();
  write_text(file, "cam0:\n  camera_model: pinhole\n  intrinsics: [1, 2, 3, 4]\n  resolution: [10, 10]\n");
  EXPECT_EQ(error_of([&] { load_calibration(file); }),
            name + ": missing field cam0.T_cam_imu (a camchain without the IMU: run kalibr_calibrate_imu_camera)");
  std::string text = kKalibrCamchain;
  text.replace(text.find("camera_model: eucm"), 18, "camera_model: fov ");
  write_text(file, text);
  EXPECT_EQ(error_of([&] { load_calibration(file); }),
            name + ": cam2.camera_model = \"fov\" is not supported (expected one of: pinhole, omni, ds, eucm)");
  text = kKalibrCamchain;
  const std::string omni_intrinsics = "intrinsics: [0.9, 700.0, 701.0, 320.0, 240.0]";
  text.replace(text.find(omni_intrinsics), omni_intrinsics.size(), "intrinsics: [700.0, 701.0, 320.0, 240.0]");
  write_text(file, text);
  EXPECT_EQ(error_of([&] { load_calibration(file); }), name + ": cam3.intrinsics has 4 entries (expected 5)");
  write_text(file, "cam0: [1, 2\n");
  EXPECT_NE(error_of([&] { load_calibration(file); }).find(name + ":2: not valid YAML"), std::string::npos)
      << error_of([&] { load_calibration(file); });
  write_text(file, "foo: 1\n");
  EXPECT_EQ(error_of([&] { load_calibration(file); }),
            name + ": missing field cam0 (expected a Kalibr camchain with cam0, cam1, ...)");
}

}  // namespace
}  // namespace vkvio::io
