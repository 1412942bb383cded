// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/duplicate_tracks.hpp"

#include <algorithm>
#include <numeric>

#include "vkvio/frontend/keypoint_ids.hpp"

namespace vkvio::frontend {

std::vector<uint8_t> duplicate_tracks(const std::vector<Keypoint>& points, const std::vector<Keypoint>& cam0,
                                      float radius_px) {
  std::vector<uint8_t> duplicate(points.size(), 0);
  if (!(radius_px > 0) || points.size() < 2) return duplicate;
  std::vector<uint8_t> paired(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) paired[i] = find_by_id(cam0, points[i].id) != nullptr;
  // Rank order: paired first, then by id (points are in ascending id already, so a stable
  // partition keeps that order inside each group).
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_partition(order.begin(), order.end(), [&](std::size_t i) { return paired[i] != 0; });
  // Greedy: each point against the points kept before it. Quadratic, but a camera holds a few
  // hundred points (cells × points per cell), so this is tens of microseconds beside the tracking.
  const float radius2_px2 = radius_px * radius_px;
  std::vector<std::size_t> kept;
  kept.reserve(points.size());
  for (const std::size_t i : order) {
    const bool near = std::any_of(kept.begin(), kept.end(), [&](std::size_t k) {
      return (points[k].px - points[i].px).squaredNorm() < radius2_px2;
    });
    if (near) {
      duplicate[i] = 1;
    } else {
      kept.push_back(i);
    }
  }
  return duplicate;
}

void erase_duplicate_tracks(std::vector<Keypoint>& points, const std::vector<Keypoint>& cam0, float radius_px) {
  const std::vector<uint8_t> duplicate = duplicate_tracks(points, cam0, radius_px);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (duplicate[i] == 0) points[kept++] = points[i];
  }
  points.resize(kept);
}

}  // namespace vkvio::frontend
