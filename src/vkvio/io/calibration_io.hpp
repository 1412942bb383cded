// SPDX-License-Identifier: BSD-3-Clause
// Rig calibration files → camera::Calibration, and back to Basalt's JSON. Formats:
//  - Basalt calibration JSON (cereal, top-level "value0"), any number of cameras, all
//    models including Monado's "pinhole-radtan8";
//  - an EuRoC/ASL folder (the dataset root or its mav0/): camN/sensor.yaml + imu0/sensor.yaml;
//  - Kalibr camchain(-imucam) YAML, with the IMU noise from an imu*.yaml beside it;
//  - KITTI calib_cam_to_cam.txt / calib.txt (io/kitti_calibration.hpp).
// Errors are vkvio::Error with one line naming the file and the field.
#pragma once

#include <filesystem>
#include <string_view>

#include "vkvio/camera/calibration.hpp"

namespace vkvio::io {

enum class CalibrationFormat { BasaltJson, Euroc, Kalibr, Kitti };

std::string_view calibration_format_name(CalibrationFormat format);

/// Which reader `path` needs: a .json (or any file starting with '{') is Basalt JSON; a folder with
/// mav0/ or cam0/sensor.yaml, or a camN/sensor.yaml itself, is EuRoC; a YAML with a top-level cam0
/// is Kalibr; a .txt or a folder holding calib_cam_to_cam.txt is KITTI. Throws when none fits.
CalibrationFormat detect_calibration_format(const std::filesystem::path& path);

/// Reads any supported format (detect_calibration_format).
camera::Calibration load_calibration(const std::filesystem::path& path);

/// Basalt's JSON. Absent IMU fields keep ImuCalibration's defaults (Basalt's code defaults);
/// radtan8 without "rpmax" (or with −1) gets it estimated from the distortion.
camera::Calibration load_basalt_calibration_json(const std::filesystem::path& path);

/// `path` is the dataset root or its mav0/ folder. Pinhole + radial-tangential (k1 k2 p1 p2)
/// becomes pinhole-radtan8 with k3..k6 = 0, + equidistant becomes kb4; T_imu_cam = T_BS(imu)⁻¹·T_BS(cam).
camera::Calibration load_euroc_calibration(const std::filesystem::path& path);

/// Kalibr camchain YAML (T_cam_imu per camera; camera_model pinhole/omni/ds/eucm; distortion
/// radtan/equidistant/none). The IMU noise comes from `imu_yaml` when given, else from the
/// imu-<name>.yaml / imu.yaml beside a camchain-imucam-<name>.yaml, else keeps the defaults.
camera::Calibration load_kalibr_calibration(const std::filesystem::path& camchain_yaml,
                                            const std::filesystem::path& imu_yaml = {});

/// Writes Basalt's layout (readable by Basalt and by load_basalt_calibration_json, round trip exact
/// to the last bit of every double).
void save_calibration_json(const camera::Calibration& calibration, const std::filesystem::path& path);

}  // namespace vkvio::io
