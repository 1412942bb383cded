// SPDX-License-Identifier: BSD-3-Clause
// Decoding of the three ROS message types a VIO recording needs (sensor_msgs/Image,
// sensor_msgs/CompressedImage, sensor_msgs/Imu) from their two wire formats: ROS 1 serialization
// (little-endian, packed, strings and arrays prefixed by a uint32 length) and ROS 2's CDR
// (4-byte encapsulation header, fields aligned to their size, strings NUL-terminated). Written
// from the public message definitions; no ROS installation is needed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>

namespace vkvio::io {

enum class RosWireFormat { Ros1, Cdr };

enum class RosMessageKind { Other, Image, CompressedImage, Imu };

/// Kind of a message type name in either spelling ("sensor_msgs/Image", "sensor_msgs/msg/Image").
RosMessageKind ros_message_kind(const std::string& type_name);

struct RosImageMessage {
  int64_t header_t_ns = 0;
  uint32_t width = 0;
  uint32_t height = 0;
  std::string encoding;
  bool is_bigendian = false;
  uint32_t step_bytes = 0;
  std::span<const uint8_t> data;  ///< points into the message bytes
};

struct RosCompressedImageMessage {
  int64_t header_t_ns = 0;
  std::string format;
  std::span<const uint8_t> data;  ///< points into the message bytes
};

struct RosImuMessage {
  int64_t header_t_ns = 0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};

/// Each throws vkvio::Error starting with `where` (e.g. "rec.bag: message 12 on /cam0") when the
/// bytes end early or hold an impossible value (a length past the end, a negative time).
RosImageMessage decode_ros_image(std::span<const uint8_t> bytes, RosWireFormat format, const std::string& where);
RosCompressedImageMessage decode_ros_compressed_image(std::span<const uint8_t> bytes, RosWireFormat format,
                                                      const std::string& where);
RosImuMessage decode_ros_imu(std::span<const uint8_t> bytes, RosWireFormat format, const std::string& where);
/// Only the header's stamp (the first field of all three types).
int64_t decode_ros_header_stamp_ns(std::span<const uint8_t> bytes, RosWireFormat format, const std::string& where);

}  // namespace vkvio::io
