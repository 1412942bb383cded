// SPDX-License-Identifier: BSD-3-Clause
// Renders one frame of `vkvio track --draw`: the cameras side by side, each keypoint with the
// last positions of its track (green: tracked, red: new this frame, cyan: also seen by cam0 in
// another camera).
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <unordered_map>
#include <vector>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/observations.hpp"

namespace vkvio::app {

class TrackDrawer {
 public:
  /// Remembers the positions of every track (call for every frame, drawn or not).
  void update(const FrameObservations& observations);
  /// Writes the frame with the tracks as an RGB PNG.
  void draw(const FrameSet& frames, const FrameObservations& observations, const std::filesystem::path& path) const;

 private:
  static constexpr std::size_t kHistory = 12;
  std::vector<std::unordered_map<KeypointId, std::deque<Eigen::Vector2f>>> history_;  ///< per camera
};

}  // namespace vkvio::app
