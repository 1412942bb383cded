// SPDX-License-Identifier: BSD-3-Clause
// What a whole run's frame health adds up to: how many frames were in each state and why, how
// many trajectory segments there are, and the longest stretch over which vision contributed
// nothing. A run whose vision gave nothing for longer than a short span is not a success, however
// plausible its trajectory looks (a standing vehicle on the IMU alone scores a fine ATE).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vkvio/odometry/odometry.hpp"

namespace vkvio::pipeline {

struct RunHealth {
  /// Frames per odometry::frame_health_name, and per state the reasons (classify_frame) counted.
  std::map<std::string, std::size_t> frames_per_state;
  std::map<std::string, std::map<std::string, std::size_t>> reasons_per_state;
  std::size_t poses = 0;
  int segments = 0;  ///< trajectory segments with poses (0 without poses)
  /// From the first frame to the first that vision contributed to (ok or degraded): the
  /// estimator initialising, and a rig without stereo overlap waiting for motion to triangulate.
  double vision_start_s = 0.0;
  double max_vision_start_s = 5.0;  ///< the limit it was checked against
  /// After vision started: the longest sensor-time span with no frame vision contributed to,
  /// from the last such frame before to the next one after (or the last frame).
  double longest_vision_gap_s = 0.0;
  int64_t vision_gap_from_t_ns = 0;
  int64_t vision_gap_to_t_ns = 0;
  double max_vision_gap_s = 1.0;  ///< the limit it was checked against
  /// A limit exceeded, or no frame got a pose: vision contributed too little.
  bool vision_failed = false;
  std::string failure;  ///< one line: why, with the numbers; empty when fine
};

/// `results` in frame order; `max_vision_gap_s` the allowed span without vision once it started,
/// `max_vision_start_s` the allowed time before it starts.
[[nodiscard]] RunHealth summarize_health(const std::vector<odometry::FrameResult>& results, double max_vision_gap_s,
                                         double max_vision_start_s = 5.0);

/// summary.json's "health".
[[nodiscard]] nlohmann::json to_json(const RunHealth& health);

/// "health: 280 ok, 15 degraded (camera 1 sees no points 15), 0 lost, 1 not_initialised, 0 dropped;
/// 1 segment; longest span without vision 0.10 s"
[[nodiscard]] std::string format_health_line(const RunHealth& health);

}  // namespace vkvio::pipeline
