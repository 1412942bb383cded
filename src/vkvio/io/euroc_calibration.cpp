// SPDX-License-Identifier: BSD-3-Clause
// EuRoC/ASL sensor.yaml files (one per sensor, T_BS = sensor pose in the body frame).
#include <fmt/format.h>

#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/yaml_field.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;
using detail::YamlField;

namespace {

fs::path find_mav0(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path / "mav0", ec)) return path / "mav0";
  if (fs::is_regular_file(path / "cam0" / "sensor.yaml", ec)) return path;
  throw make_error("{}: not an EuRoC/ASL folder (expected mav0/cam0/sensor.yaml or cam0/sensor.yaml in it)",
                   path.string());
}

/// Pinhole intrinsics + the distortion model name → one of our models.
camera::CameraModel<double> euroc_camera(const YamlField& yaml) {
  const std::string model = yaml["camera_model"].string();
  if (model != "pinhole") {
    yaml["camera_model"].fail(fmt::format("= \"{}\" is not supported (expected pinhole)", model));
  }
  const auto k = yaml["intrinsics"].numbers(4);
  const std::string distortion = yaml.has("distortion_model") ? yaml["distortion_model"].string() : "none";
  if (distortion == "radial-tangential" || distortion == "radtan") {
    const auto d = yaml["distortion_coefficients"].numbers(4);
    Eigen::VectorXd p(12);
    p << k[0], k[1], k[2], k[3], d[0], d[1], d[2], d[3], 0, 0, 0, 0;
    return camera::CameraModel<double>(camera::CameraType::PinholeRadtan8, p, -1.0);
  }
  if (distortion == "equidistant") {
    const auto d = yaml["distortion_coefficients"].numbers(4);
    Eigen::VectorXd p(8);
    p << k[0], k[1], k[2], k[3], d[0], d[1], d[2], d[3];
    return camera::CameraModel<double>(camera::CameraType::KannalaBrandt4, p);
  }
  if (distortion == "none") {
    return camera::CameraModel<double>(camera::CameraType::Pinhole, Eigen::Vector4d(k[0], k[1], k[2], k[3]));
  }
  yaml["distortion_model"].fail(
      fmt::format("= \"{}\" is not supported (expected one of: radial-tangential, equidistant, none)", distortion));
}

}  // namespace

camera::Calibration load_euroc_calibration(const fs::path& path) {
  const fs::path mav0 = find_mav0(path);
  const fs::path imu_file = mav0 / "imu0" / "sensor.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(imu_file, ec))
    throw make_error("{}: missing (the IMU's calibration of this EuRoC folder)", imu_file.string());
  const YamlField imu_yaml = YamlField::load(imu_file);
  const SE3d T_body_imu = imu_yaml["T_BS"].transform();

  camera::Calibration calib;
  auto& imu = calib.imu;
  imu.imu_update_rate_hz = imu_yaml["rate_hz"].number();
  imu.gyro_noise_std.setConstant(imu_yaml["gyroscope_noise_density"].number());
  imu.gyro_bias_std.setConstant(imu_yaml["gyroscope_random_walk"].number());
  imu.accel_noise_std.setConstant(imu_yaml["accelerometer_noise_density"].number());
  imu.accel_bias_std.setConstant(imu_yaml["accelerometer_random_walk"].number());

  const SE3d T_imu_body = T_body_imu.inverse();
  for (int i = 0;; ++i) {
    const fs::path cam_file = mav0 / fmt::format("cam{}", i) / "sensor.yaml";
    if (!fs::is_regular_file(cam_file, ec)) break;
    const YamlField yaml = YamlField::load(cam_file);
    calib.T_imu_cam.push_back(T_imu_body * yaml["T_BS"].transform());
    calib.cameras.push_back(euroc_camera(yaml));
    const auto res = yaml["resolution"].numbers(2);
    if (!(res[0] >= 1 && res[1] >= 1))
      yaml["resolution"].fail(fmt::format("= [{}, {}] is not a valid image size", res[0], res[1]));
    calib.resolution.emplace_back(static_cast<int>(res[0]), static_cast<int>(res[1]));
  }
  if (calib.cameras.empty()) throw make_error("{}: no cam0/sensor.yaml", mav0.string());
  return calib;
}

}  // namespace vkvio::io
