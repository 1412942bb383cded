// SPDX-License-Identifier: BSD-3-Clause
// Per-camera track bookkeeping of a frontend run: points per frame, frame-to-frame survival and
// track lengths (what `vkvio track` reports and what the frontend tests assert on).
#pragma once

#include <cstddef>
#include <unordered_map>
#include <vector>

#include "vkvio/core/observations.hpp"

namespace vkvio::frontend {

class TrackStatistics {
 public:
  void add(const FrameObservations& observations);

  [[nodiscard]] std::size_t num_frames() const { return points_.size(); }
  [[nodiscard]] std::size_t num_cameras() const { return active_.size(); }
  /// Keypoints of camera `cam` in every frame added.
  [[nodiscard]] std::vector<int> points_per_frame(std::size_t cam) const;
  /// Per frame after the first with points: the fraction of the previous frame's ids of `cam`
  /// that are still there.
  [[nodiscard]] const std::vector<double>& survival(std::size_t cam) const { return survival_[cam]; }
  /// Length in frames of every track of `cam`: ended ones and those still alive.
  [[nodiscard]] std::vector<int> track_lengths(std::size_t cam) const;

 private:
  std::vector<std::vector<int>> points_;                     ///< [frame][cam]
  std::vector<std::unordered_map<KeypointId, int>> active_;  ///< per camera: id → length so far
  std::vector<std::vector<int>> ended_;                      ///< per camera
  std::vector<std::vector<double>> survival_;                ///< per camera
};

/// The median of `values` (0 for none); takes a copy because it partially sorts.
double median(std::vector<double> values);

}  // namespace vkvio::frontend
