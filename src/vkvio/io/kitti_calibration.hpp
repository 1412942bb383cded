// SPDX-License-Identifier: BSD-3-Clause
// KITTI's rectified stereo calibration as a VkVIO rig: two pinhole cameras, the IMU frame taken
// to be the left camera's (KITTI's IMU is not used; there is no IMU data in these readers).
#pragma once

#include <filesystem>

#include "vkvio/camera/calibration.hpp"

namespace vkvio::io {

/// Reads a raw drive's calib_cam_to_cam.txt (P_rect_00, P_rect_01, S_rect_00/01 for the image
/// size) or an odometry sequence's calib.txt (P0, P1; the size comes from the first PNG of the
/// image_0/ folder beside it, and stays 0×0 when there is none). cam1's position in the cam0 frame
/// is recovered from P1 = K·[I | t]: t = K⁻¹·P1(:,3), so for KITTI T_imu_cam[1] ≈ (0.537, 0, 0).
/// Throws vkvio::Error naming the file and the key that is missing or malformed.
camera::Calibration load_kitti_calibration(const std::filesystem::path& path);

}  // namespace vkvio::io
