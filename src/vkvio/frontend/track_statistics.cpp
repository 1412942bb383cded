// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/track_statistics.hpp"

#include <algorithm>

namespace vkvio::frontend {

void TrackStatistics::add(const FrameObservations& observations) {
  const std::size_t num_cams = observations.cams.size();
  if (active_.size() < num_cams) {
    active_.resize(num_cams);
    ended_.resize(num_cams);
    survival_.resize(num_cams);
  }
  std::vector<int> counts(active_.size(), 0);
  for (std::size_t cam = 0; cam < active_.size(); ++cam) {
    std::unordered_map<KeypointId, int> next;
    int survivors = 0;
    if (cam < num_cams) {
      counts[cam] = static_cast<int>(observations.cams[cam].size());
      for (const Keypoint& kp : observations.cams[cam]) {
        const auto it = active_[cam].find(kp.id);
        if (it != active_[cam].end()) ++survivors;
        next.emplace(kp.id, it != active_[cam].end() ? it->second + 1 : 1);
      }
    }
    if (!active_[cam].empty()) {
      survival_[cam].push_back(static_cast<double>(survivors) / static_cast<double>(active_[cam].size()));
    }
    for (const auto& [id, length] : active_[cam]) {
      if (next.find(id) == next.end()) ended_[cam].push_back(length);
    }
    active_[cam] = std::move(next);
  }
  points_.push_back(std::move(counts));
}

std::vector<int> TrackStatistics::points_per_frame(std::size_t cam) const {
  std::vector<int> counts;
  counts.reserve(points_.size());
  for (const auto& frame : points_) counts.push_back(cam < frame.size() ? frame[cam] : 0);
  return counts;
}

std::vector<int> TrackStatistics::track_lengths(std::size_t cam) const {
  std::vector<int> lengths = ended_[cam];
  for (const auto& [id, length] : active_[cam]) lengths.push_back(length);
  std::sort(lengths.begin(), lengths.end());
  return lengths;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace vkvio::frontend
