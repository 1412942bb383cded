// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/keypoint_ids.hpp"

#include <algorithm>

namespace vkvio::frontend {

bool precedes_in_id_order(const NewKeypoint& a, const NewKeypoint& b) {
  if (a.cell != b.cell) return a.cell < b.cell;
  if (a.score != b.score) return a.score > b.score;
  if (a.y != b.y) return a.y < b.y;
  return a.x < b.x;
}

const Keypoint* find_by_id(const std::vector<Keypoint>& ascending_ids, KeypointId id) {
  const auto it = std::lower_bound(ascending_ids.begin(), ascending_ids.end(), id,
                                   [](const Keypoint& k, KeypointId v) { return k.id < v; });
  return it != ascending_ids.end() && it->id == id ? &*it : nullptr;
}

void KeypointIdAllocator::assign(std::vector<NewKeypoint> fresh, std::vector<Keypoint>& out) {
  std::sort(fresh.begin(), fresh.end(), precedes_in_id_order);
  out.reserve(out.size() + fresh.size());
  for (const NewKeypoint& k : fresh) {
    out.push_back(
        {next_++, Eigen::Vector2f(static_cast<float>(k.x), static_cast<float>(k.y)), static_cast<float>(k.score)});
  }
}

}  // namespace vkvio::frontend
