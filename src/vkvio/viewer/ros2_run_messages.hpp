// SPDX-License-Identifier: BSD-3-Clause
// A run's results as ROS 2 messages (CDR), for the MCAP export and the Foxglove WebSocket server:
// nav_msgs/Odometry, tf2_msgs/TFMessage, nav_msgs/Path, sensor_msgs/PointCloud2,
// sensor_msgs/CompressedImage and std_msgs/Float64. Frames: "world" (the estimator's world, z up
// against gravity), "imu" (the body), "camK" (the cameras, from the calibration's T_imu_cam).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::viewer {

inline constexpr std::string_view kWorldFrame = "world";
inline constexpr std::string_view kBodyFrame = "imu";

/// nav_msgs/Odometry: pose in the world frame, twist in the body frame (linear only: the estimate
/// has no angular rate). Covariances from the estimate's 15×15 when it has one (pose: position
/// and world-frame rotation; twist: the velocity's rotated into the body frame), else all zero.
std::vector<uint8_t> odometry_message(const backend::PoseEstimate& pose);
/// tf2_msgs/TFMessage with one transform per (parent, child, T_parent_child), all at `t_ns`.
struct NamedTransform {
  std::string parent;
  std::string child;
  SE3d T_parent_child;
};
std::vector<uint8_t> tf_message(int64_t t_ns, const std::vector<NamedTransform>& transforms);
/// nav_msgs/Path of the poses (t_ns, T_world_imu), stamped `t_ns`.
std::vector<uint8_t> path_message(int64_t t_ns, const std::vector<std::pair<int64_t, SE3d>>& poses);
/// sensor_msgs/PointCloud2 of float32 x, y, z points in the world frame.
std::vector<uint8_t> point_cloud_message(int64_t t_ns, const std::vector<Eigen::Vector3d>& points_world);
/// sensor_msgs/CompressedImage.
std::vector<uint8_t> compressed_image_message(int64_t t_ns, std::string_view frame_id, std::string_view format,
                                              std::span<const uint8_t> data);
/// std_msgs/Float64.
std::vector<uint8_t> float64_message(double value);

}  // namespace vkvio::viewer
