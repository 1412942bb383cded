// SPDX-License-Identifier: BSD-3-Clause
// What the bag dataset reader needs from a bag file, whatever its container: the topics, one pass
// over every message in file order, and reading one message again later by its reference. A ROS 1
// .bag and a ROS 2 SQLite bag implement it.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "vkvio/io/ros_messages.hpp"

namespace vkvio::io {

struct BagTopic {
  std::string name;  ///< "/cam0/image_raw"
  std::string type;  ///< "sensor_msgs/Image" (ROS 1) or "sensor_msgs/msg/Image" (ROS 2)
};

/// Where a message lies, opaque to everyone but its source.
struct BagMessageRef {
  uint64_t a = 0;
  uint64_t b = 0;
  uint32_t length = 0;
};

struct BagMessage {
  std::size_t topic = 0;     ///< index into topics()
  int64_t receive_t_ns = 0;  ///< when the recorder got it (the bag's time)
  BagMessageRef ref;
  std::span<const uint8_t> bytes;  ///< valid during the callback only
};

/// How far the pass over the messages got: a truncated or corrupt bag yields what comes before
/// the damage and says here where it stopped.
struct BagScanResult {
  bool complete = true;
  std::string stopped_reason;  ///< one line naming the file and the byte offset or row
};

class BagSource {
 public:
  virtual ~BagSource() = default;
  [[nodiscard]] virtual RosWireFormat wire_format() const = 0;
  /// The bag file or folder, for messages.
  [[nodiscard]] virtual const std::string& name() const = 0;
  /// Topics known so far (a ROS 1 bag announces a topic's connection before its first message;
  /// `topic` indices of messages already seen stay valid).
  [[nodiscard]] virtual const std::vector<BagTopic>& topics() const = 0;
  /// Calls `on_message` for every message in file order. `wanted(topic)` may skip a topic's bytes.
  /// `progress(done, total)` is called between messages or chunks.
  virtual BagScanResult scan(const std::function<bool(std::size_t topic)>& wanted,
                             const std::function<void(const BagMessage&)>& on_message,
                             const std::function<void(uint64_t done, uint64_t total)>& progress) = 0;
  /// The bytes of a message seen during scan(); thread-safe. Throws vkvio::Error naming the file.
  [[nodiscard]] virtual std::vector<uint8_t> read(const BagMessageRef& ref) const = 0;
};

}  // namespace vkvio::io
