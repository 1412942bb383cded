// SPDX-License-Identifier: BSD-3-Clause
// How a ROS bag becomes a dataset: which topics, which clock, how cameras are paired.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "vkvio/core/warning_sink.hpp"

namespace vkvio::io {

enum class BagStamps {
  Header,  ///< each message's header.stamp (the sensor's time; what a calibration's time offset refers to)
  Bag,     ///< the time the recorder received it
};

/// "header" or "bag"; throws vkvio::Error naming the accepted values.
BagStamps bag_stamps_from_name(std::string_view name);

struct BagOptions {
  /// Topics to use: one sensor_msgs/Imu and the image topics, cameras in the order given. Empty:
  /// the one Imu topic and every Image/CompressedImage topic sorted by name.
  std::vector<std::string> topics;
  BagStamps stamps = BagStamps::Header;
  /// Images of camera k > 0 join camera 0's image of the nearest stamp within this tolerance;
  /// the rest are counted as unmatched and reported.
  int64_t pair_tolerance_ns = 5'000'000;
  /// Receives warnings (a cut-off bag, unmatched images); stderr "warning: ..." when empty.
  WarningSink on_warning;
  /// Progress of the pass over the bag on opening (bytes of a ROS 1 bag, messages of a ROS 2 one):
  /// called now and then with (done, total). When empty, a percentage is shown on stderr if it is
  /// a terminal (opening a large recording takes a while).
  std::function<void(uint64_t done, uint64_t total)> on_progress;
};

}  // namespace vkvio::io
