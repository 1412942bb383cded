// SPDX-License-Identifier: BSD-3-Clause
// Kalibr's camchain(-imucam).yaml (cam0, cam1, … each with T_cam_imu) and imu.yaml.
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/yaml_field.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;
using detail::YamlField;

namespace {

camera::CameraModel<double> kalibr_camera(const YamlField& cam) {
  using camera::CameraType;
  const std::string model = cam["camera_model"].string();
  const std::string distortion = cam.has("distortion_model") ? cam["distortion_model"].string() : "none";
  const YamlField intr = cam["intrinsics"];
  const auto coeffs = [&](std::size_t n) { return cam["distortion_coeffs"].numbers(n); };
  const auto no_distortion = [&] {
    if (distortion != "none") {
      cam["distortion_model"].fail(
          fmt::format("= \"{}\" cannot be combined with camera_model {} (expected none)", distortion, model));
    }
  };
  if (model == "pinhole") {
    const auto k = intr.numbers(4);
    if (distortion == "radtan") {
      const auto d = coeffs(4);  // k1 k2 r1 r2 (r = OpenCV's p)
      Eigen::VectorXd p(12);
      p << k[0], k[1], k[2], k[3], d[0], d[1], d[2], d[3], 0, 0, 0, 0;
      return camera::CameraModel<double>(CameraType::PinholeRadtan8, p, -1.0);
    }
    if (distortion == "equidistant") {
      const auto d = coeffs(4);
      Eigen::VectorXd p(8);
      p << k[0], k[1], k[2], k[3], d[0], d[1], d[2], d[3];
      return camera::CameraModel<double>(CameraType::KannalaBrandt4, p);
    }
    if (distortion == "none")
      return camera::CameraModel<double>(CameraType::Pinhole, Eigen::Vector4d(k[0], k[1], k[2], k[3]));
    cam["distortion_model"].fail(
        fmt::format("= \"{}\" is not supported with pinhole (expected one of: radtan, equidistant, none)", distortion));
  }
  if (model == "omni") {
    // Mei's unified model [ξ fu fv pu pv]: u = fu·x/(z + ξρ) + pu. Basalt's UCM writes the same map
    // as fx·x/(αρ + (1−α)z) with α = ξ/(1+ξ), fx = fu/(1+ξ).
    no_distortion();
    const auto k = intr.numbers(5);
    const double xi = k[0];
    Eigen::VectorXd p(5);
    p << k[1] / (1 + xi), k[2] / (1 + xi), k[3], k[4], xi / (1 + xi);
    return camera::CameraModel<double>(CameraType::Ucm, p);
  }
  if (model == "ds") {
    no_distortion();
    const auto k = intr.numbers(6);  // ξ α fu fv pu pv
    Eigen::VectorXd p(6);
    p << k[2], k[3], k[4], k[5], k[0], k[1];
    return camera::CameraModel<double>(CameraType::DoubleSphere, p);
  }
  if (model == "eucm") {
    no_distortion();
    const auto k = intr.numbers(6);  // α β fu fv pu pv
    Eigen::VectorXd p(6);
    p << k[2], k[3], k[4], k[5], k[0], k[1];
    return camera::CameraModel<double>(CameraType::Eucm, p);
  }
  cam["camera_model"].fail(fmt::format("= \"{}\" is not supported (expected one of: pinhole, omni, ds, eucm)", model));
}

/// imu-<name>.yaml for camchain-imucam-<name>.yaml, else imu.yaml, in the same folder.
fs::path find_imu_yaml(const fs::path& camchain) {
  const std::string stem = camchain.stem().string();
  const fs::path dir = camchain.parent_path();
  std::vector<fs::path> candidates;
  for (const std::string prefix : {"camchain-imucam-", "camchain-"}) {
    if (stem.rfind(prefix, 0) == 0) candidates.push_back(dir / ("imu-" + stem.substr(prefix.size()) + ".yaml"));
  }
  candidates.push_back(dir / "imu.yaml");
  std::error_code ec;
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return c;
  }
  return {};
}

void read_kalibr_imu(const fs::path& path, camera::ImuCalibration& imu) {
  const YamlField doc = YamlField::load(path);
  // Kalibr's output nests everything under imu0; its input imu.yaml is flat.
  const YamlField yaml = doc.has("imu0") ? doc["imu0"] : doc;
  imu.accel_noise_std.setConstant(yaml["accelerometer_noise_density"].number());
  imu.accel_bias_std.setConstant(yaml["accelerometer_random_walk"].number());
  imu.gyro_noise_std.setConstant(yaml["gyroscope_noise_density"].number());
  imu.gyro_bias_std.setConstant(yaml["gyroscope_random_walk"].number());
  if (yaml.has("update_rate")) imu.imu_update_rate_hz = yaml["update_rate"].number();
}

}  // namespace

camera::Calibration load_kalibr_calibration(const fs::path& camchain_yaml, const fs::path& imu_yaml) {
  const YamlField doc = YamlField::load(camchain_yaml);
  if (!doc.has("cam0"))
    throw make_error("{}: missing field cam0 (expected a Kalibr camchain with cam0, cam1, ...)",
                     camchain_yaml.string());
  camera::Calibration calib;
  for (int i = 0;; ++i) {
    const std::string key = fmt::format("cam{}", i);
    if (!doc.has(key)) break;
    const YamlField cam = doc[key];
    if (!cam.has("T_cam_imu")) {
      throw make_error("{}: missing field {}.T_cam_imu (a camchain without the IMU: run kalibr_calibrate_imu_camera)",
                       camchain_yaml.string(), key);
    }
    calib.T_imu_cam.push_back(cam["T_cam_imu"].transform().inverse());
    calib.cameras.push_back(kalibr_camera(cam));
    const auto res = cam["resolution"].numbers(2);
    if (!(res[0] >= 1 && res[1] >= 1))
      cam["resolution"].fail(fmt::format("= [{}, {}] is not a valid image size", res[0], res[1]));
    calib.resolution.emplace_back(static_cast<int>(res[0]), static_cast<int>(res[1]));
    // Kalibr: t_imu = t_cam + timeshift_cam_imu (seconds). Kept like Basalt's cam_time_offset_ns, not applied.
    if (i == 0 && cam.has("timeshift_cam_imu")) {
      calib.cam_time_offset_ns = static_cast<int64_t>(std::llround(cam["timeshift_cam_imu"].number() * 1e9));
    }
  }
  const fs::path imu_path = imu_yaml.empty() ? find_imu_yaml(camchain_yaml) : imu_yaml;
  if (!imu_path.empty()) read_kalibr_imu(imu_path, calib.imu);
  return calib;
}

}  // namespace vkvio::io
