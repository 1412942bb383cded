// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vkvio {

/// Ids come from one 64-bit counter per frontend, starting at 0, never reused.
using KeypointId = uint64_t;

/// A keypoint of one camera in one frame, at level-0 pixel coordinates.
struct Keypoint {
  KeypointId id = 0;
  Eigen::Vector2f px = Eigen::Vector2f::Zero();
  float score = 0;  ///< FAST score at detection, carried along the track
};

/// Per camera, the keypoints sorted by ascending id.
using KeypointsPerCamera = std::vector<std::vector<Keypoint>>;

/// What the frontend hands the backend for one frame (the two only meet through this type).
struct FrameObservations {
  int64_t t_ns = 0;
  std::size_t frame_index = 0;
  KeypointsPerCamera cams;
};

/// Per-frame frontend stage times in milliseconds (GPU timestamps for Vulkan, host clocks for CPU).
struct FrontendStageTimes {
  double pyramid_ms = 0;
  double tracking_ms = 0;
  double detection_ms = 0;
  double matching_ms = 0;
  double total_ms = 0;  ///< host wall time of the whole frame
};

}  // namespace vkvio
