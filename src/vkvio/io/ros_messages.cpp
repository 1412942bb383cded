// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/ros_messages.hpp"

#include <cstring>

#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

/// Reads fields in order from either wire format. CDR aligns each primitive to its size, counted
/// from the end of the 4-byte encapsulation header; ROS 1 packs them.
class WireCursor {
 public:
  WireCursor(std::span<const uint8_t> bytes, RosWireFormat format, const std::string& where)
      : bytes_(bytes), format_(format), where_(where) {
    if (format_ == RosWireFormat::Cdr) {
      if (bytes_.size() < 4) fail("CDR encapsulation header", 4);
      // Byte 1 is the representation: 0x01 CDR little-endian, 0x00 big-endian (not written by ROS 2 on x86/ARM).
      if (bytes_[0] != 0 || bytes_[1] != 1) {
        throw make_error("{}: CDR encapsulation {:02x}{:02x} is not little-endian CDR (0001)", where_, bytes_[0],
                         bytes_[1]);
      }
      pos_ = 4;
      origin_ = 4;
    }
  }

  template <typename T>
  T read(const char* field) {
    align(sizeof(T));
    need(sizeof(T), field);
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }

  std::string read_string(const char* field) {
    const uint32_t length = read<uint32_t>(field);
    need(length, field);
    std::size_t chars = length;
    // CDR counts the terminating NUL; ROS 1 has none.
    if (format_ == RosWireFormat::Cdr && chars > 0 && bytes_[pos_ + chars - 1] == 0) --chars;
    std::string value(reinterpret_cast<const char*>(bytes_.data() + pos_), chars);
    pos_ += length;
    return value;
  }

  std::span<const uint8_t> read_byte_sequence(const char* field) {
    const uint32_t length = read<uint32_t>(field);
    need(length, field);
    std::span<const uint8_t> value = bytes_.subspan(pos_, length);
    pos_ += length;
    return value;
  }

  int64_t read_stamp_ns(const char* field) {
    // ROS 1 time is (uint32 sec, uint32 nsec); ROS 2's builtin_interfaces/Time is (int32 sec, uint32 nanosec).
    int64_t sec = 0;
    if (format_ == RosWireFormat::Ros1) {
      sec = read<uint32_t>(field);
    } else {
      sec = read<int32_t>(field);
    }
    const uint32_t nsec = read<uint32_t>(field);
    if (sec < 0 || nsec >= 1'000'000'000u) {
      throw make_error("{}: {} = {} s {} ns is not a valid time", where_, field, sec, nsec);
    }
    return sec * 1'000'000'000 + nsec;
  }

  /// std_msgs/Header: ROS 1 (uint32 seq, time stamp, string frame_id), ROS 2 (Time stamp, string frame_id).
  int64_t read_header() {
    if (format_ == RosWireFormat::Ros1) (void)read<uint32_t>("header.seq");
    const int64_t t_ns = read_stamp_ns("header.stamp");
    (void)read_string("header.frame_id");
    return t_ns;
  }

  Eigen::Vector3d read_vector3(const char* field) {
    const double x = read<double>(field);
    const double y = read<double>(field);
    const double z = read<double>(field);
    return {x, y, z};
  }

  void skip_doubles(std::size_t count, const char* field) {
    for (std::size_t i = 0; i < count; ++i) (void)read<double>(field);
  }

 private:
  void align(std::size_t size) {
    if (format_ != RosWireFormat::Cdr) return;
    const std::size_t offset = pos_ - origin_;
    pos_ += (size - offset % size) % size;
  }

  void need(std::size_t count, const char* field) const {
    if (pos_ > bytes_.size() || bytes_.size() - pos_ < count) fail(field, count);
  }

  [[noreturn]] void fail(const char* field, std::size_t count) const {
    throw make_error("{}: message ends early: {} needs {} bytes at offset {} of {}", where_, field, count, pos_,
                     bytes_.size());
  }

  std::span<const uint8_t> bytes_;
  RosWireFormat format_;
  const std::string& where_;
  std::size_t pos_ = 0;
  std::size_t origin_ = 0;
};

}  // namespace

RosMessageKind ros_message_kind(const std::string& type_name) {
  if (type_name == "sensor_msgs/Image" || type_name == "sensor_msgs/msg/Image") return RosMessageKind::Image;
  if (type_name == "sensor_msgs/CompressedImage" || type_name == "sensor_msgs/msg/CompressedImage")
    return RosMessageKind::CompressedImage;
  if (type_name == "sensor_msgs/Imu" || type_name == "sensor_msgs/msg/Imu") return RosMessageKind::Imu;
  return RosMessageKind::Other;
}

RosImageMessage decode_ros_image(std::span<const uint8_t> bytes, RosWireFormat format, const std::string& where) {
  WireCursor cursor(bytes, format, where);
  RosImageMessage m;
  m.header_t_ns = cursor.read_header();
  m.height = cursor.read<uint32_t>("height");
  m.width = cursor.read<uint32_t>("width");
  m.encoding = cursor.read_string("encoding");
  m.is_bigendian = cursor.read<uint8_t>("is_bigendian") != 0;
  m.step_bytes = cursor.read<uint32_t>("step");
  m.data = cursor.read_byte_sequence("data");
  if (static_cast<uint64_t>(m.step_bytes) * m.height > m.data.size()) {
    throw make_error("{}: image data has {} bytes, step {} x height {} needs {}", where, m.data.size(), m.step_bytes,
                     m.height, static_cast<uint64_t>(m.step_bytes) * m.height);
  }
  return m;
}

RosCompressedImageMessage decode_ros_compressed_image(std::span<const uint8_t> bytes, RosWireFormat format,
                                                      const std::string& where) {
  WireCursor cursor(bytes, format, where);
  RosCompressedImageMessage m;
  m.header_t_ns = cursor.read_header();
  m.format = cursor.read_string("format");
  m.data = cursor.read_byte_sequence("data");
  return m;
}

RosImuMessage decode_ros_imu(std::span<const uint8_t> bytes, RosWireFormat format, const std::string& where) {
  WireCursor cursor(bytes, format, where);
  RosImuMessage m;
  m.header_t_ns = cursor.read_header();
  cursor.skip_doubles(4, "orientation");
  cursor.skip_doubles(9, "orientation_covariance");
  m.gyro_rad_s = cursor.read_vector3("angular_velocity");
  cursor.skip_doubles(9, "angular_velocity_covariance");
  m.accel_m_s2 = cursor.read_vector3("linear_acceleration");
  return m;
}

int64_t decode_ros_header_stamp_ns(std::span<const uint8_t> bytes, RosWireFormat format, const std::string& where) {
  WireCursor cursor(bytes, format, where);
  if (format == RosWireFormat::Ros1) (void)cursor.read<uint32_t>("header.seq");
  return cursor.read_stamp_ns("header.stamp");
}

}  // namespace vkvio::io
