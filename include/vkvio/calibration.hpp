// SPDX-License-Identifier: BSD-3-Clause
// Public API: camera::Calibration (cameras, T_imu_cam, IMU noise) and io::load_calibration, which
// reads Basalt JSON, EuRoC sensor.yaml folders and Kalibr camchain/imu YAML (docs/file_formats.md).
#pragma once

#include "vkvio/camera/calibration.hpp"
#include "vkvio/io/calibration_io.hpp"
