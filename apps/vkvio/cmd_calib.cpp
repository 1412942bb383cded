// SPDX-License-Identifier: BSD-3-Clause
// `vkvio calib convert IN OUT`: any supported calibration (Basalt JSON, EuRoC folder, Kalibr YAML,
// KITTI txt) → Basalt's JSON layout, with a one-line summary per camera.
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "vkvio/io/calibration_io.hpp"

namespace vkvio::app {
namespace {

std::string camera_summary(const camera::Calibration& calib, std::size_t i) {
  const auto& cam = calib.cameras[i];
  std::string params;
  const auto& names = camera::param_names(cam.type());
  for (std::size_t k = 0; k < names.size(); ++k) {
    params += fmt::format("{}{}={:.6g}", k == 0 ? "" : " ", names[k], cam.params()[static_cast<Eigen::Index>(k)]);
  }
  if (cam.type() == camera::CameraType::PinholeRadtan8) params += fmt::format(" rpmax={:.6g}", cam.rpmax());
  const Eigen::Vector3d t = calib.T_imu_cam[i].translation();
  // Where the optical axis points in the IMU frame says more at a glance than a quaternion.
  const Eigen::Vector3d axis = calib.T_imu_cam[i].so3() * Eigen::Vector3d::UnitZ();
  return fmt::format(
      "cam{}: {} {}x{} {}; position in IMU ({:.4f}, {:.4f}, {:.4f}) m, optical axis ({:.3f}, {:.3f}, {:.3f})", i,
      camera::camera_type_name(cam.type()), calib.resolution[i].x(), calib.resolution[i].y(), params, t.x(), t.y(),
      t.z(), axis.x(), axis.y(), axis.z());
}

}  // namespace

void register_calib_command(CLI::App& app) {
  auto* calib = app.add_subcommand("calib", "Calibration files: convert between formats");
  calib->require_subcommand(1);
  auto* convert = calib->add_subcommand(
      "convert",
      "Read a Basalt JSON, EuRoC folder, Kalibr camchain YAML or KITTI calib txt; write Basalt's JSON layout");
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  convert->add_option("input", *input, "Calibration to read (file or EuRoC dataset folder)")->required();
  convert->add_option("output", *output, "Basalt-layout JSON to write")->required();
  convert->callback([input, output] {
    const auto format = io::detect_calibration_format(*input);
    const camera::Calibration calibration = io::load_calibration(*input);
    for (std::size_t i = 0; i < calibration.num_cameras(); ++i) fmt::print("{}\n", camera_summary(calibration, i));
    const auto& imu = calibration.imu;
    fmt::print(
        "imu: {:g} Hz, accel noise {:.3g} m/s²/√Hz, gyro noise {:.3g} rad/s/√Hz, accel bias walk {:.3g}, gyro bias "
        "walk {:.3g}\n",
        imu.imu_update_rate_hz, imu.accel_noise_std.x(), imu.gyro_noise_std.x(), imu.accel_bias_std.x(),
        imu.gyro_bias_std.x());
    io::save_calibration_json(calibration, *output);
    fmt::print("wrote {} ({} cameras, read as {})\n", *output, calibration.num_cameras(),
               io::calibration_format_name(format));
  });
}

}  // namespace vkvio::app
