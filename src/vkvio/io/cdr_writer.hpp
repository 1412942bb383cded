// SPDX-License-Identifier: BSD-3-Clause
// Serializes a ROS 2 message as CDR (little-endian, the 4-byte encapsulation header 00 01 00 00,
// every primitive aligned to its size counted from after that header, strings with a uint32
// length that includes their NUL, sequences with a uint32 element count) — the encoding
// rosbag2 stores and ros2 bag play publishes. The counterpart of ros_messages' decoder.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

namespace vkvio::io {

class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}

  template <typename T>
  CdrWriter& put(T value) {
    align(sizeof(T));
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
    return *this;
  }
  CdrWriter& str(std::string_view s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  /// uint8[] / byte[]: the count then the bytes.
  CdrWriter& octets(std::span<const uint8_t> data) {
    put<uint32_t>(static_cast<uint32_t>(data.size()));
    bytes_.insert(bytes_.end(), data.begin(), data.end());
    return *this;
  }
  /// std_msgs/Header: builtin_interfaces/Time (int32 sec, uint32 nanosec) and frame_id.
  CdrWriter& header(int64_t t_ns, std::string_view frame_id) {
    const int64_t sec = t_ns >= 0 ? t_ns / 1'000'000'000 : -((-t_ns + 999'999'999) / 1'000'000'000);
    put<int32_t>(static_cast<int32_t>(sec));
    put<uint32_t>(static_cast<uint32_t>(t_ns - sec * 1'000'000'000));
    return str(frame_id);
  }
  [[nodiscard]] const std::vector<uint8_t>& bytes() const { return bytes_; }
  [[nodiscard]] std::vector<uint8_t> take() { return std::move(bytes_); }

 private:
  void align(std::size_t n) {
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
  }
  std::vector<uint8_t> bytes_;
};

}  // namespace vkvio::io
