// SPDX-License-Identifier: BSD-3-Clause
// The bag options (--topics, --stamps, --pair-tolerance-ms) of every command that opens a dataset
// with its own options (info, convert).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/io/bag_options.hpp"

namespace vkvio::app {

struct BagCliOptions {
  std::vector<std::string> topics;
  std::string stamps = "header";
  double pair_tolerance_ms = 5.0;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--topics", topics,
                    "Bag topics to use: one sensor_msgs/Imu and the image topics in camera order (default: the Imu "
                    "topic and every image topic sorted by name)")
        ->delimiter(',');
    cmd->add_option("--stamps", stamps, "Bag message times: header (header.stamp) or bag (receive time)")
        ->capture_default_str();
    cmd->add_option("--pair-tolerance-ms", pair_tolerance_ms,
                    "Bag cameras: images within this of camera 0's form a frame set")
        ->capture_default_str();
  }

  [[nodiscard]] io::BagOptions to_bag_options() const {
    if (!(pair_tolerance_ms >= 0.0) || !std::isfinite(pair_tolerance_ms)) {
      throw make_error("--pair-tolerance-ms {}: expected a finite value >= 0", pair_tolerance_ms);
    }
    io::BagOptions options;
    options.topics = topics;
    options.stamps = io::bag_stamps_from_name(stamps);
    options.pair_tolerance_ns = static_cast<int64_t>(std::llround(pair_tolerance_ms * 1e6));
    return options;
  }
};

}  // namespace vkvio::app
