// SPDX-License-Identifier: BSD-3-Clause
// Physical validation of a rig calibration: values that parse but cannot be right (a focal length
// ≤ 0, a principal point outside the image, two cameras at one optical centre, a noise density
// ≤ 0, ...). The readers check the syntax; these checks the physics, before the first frame.
#pragma once

#include <string_view>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/input_findings.hpp"

namespace vkvio::camera {

/// Appends one finding per problem to `out`, each naming `source` (the calibration file) and the
/// field in Basalt's JSON names (value0.intrinsics[i].intrinsics.cx, value0.T_imu_cam[i], ...).
/// `imu_fields` false: the IMU's noise, rate and biases are not checked (a command that uses no
/// IMU, `vkvio track`, on a camera-only calibration such as KITTI's with imu_update_rate 0).
void check_calibration(const Calibration& calibration, std::string_view source, InputFindings& out,
                       bool imu_fields = true);

/// The distance between the optical centres of cameras `a` and `b` (metres).
[[nodiscard]] double baseline_m(const Calibration& calibration, std::size_t a, std::size_t b);

/// Whether cameras `a` and `b` look into the same half-space (optical axes less than 90° apart):
/// the pairs whose images the frontend matches and the backend triangulates across.
[[nodiscard]] bool views_overlap(const Calibration& calibration, std::size_t a, std::size_t b);

}  // namespace vkvio::camera
