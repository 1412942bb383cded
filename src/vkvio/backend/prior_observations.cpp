// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/prior_observations.hpp"

namespace vkvio::backend {

void PriorObservations::record(const std::vector<KeypointId>& ids, int64_t t_ns) {
  for (const KeypointId id : ids) newest_ns_.insert_or_assign(id, t_ns);
}

int64_t PriorObservations::newest_in_prior_ns(KeypointId id) const {
  const auto it = newest_ns_.find(id);
  return it == newest_ns_.end() ? INT64_MIN : it->second;
}

void PriorObservations::forget_before(int64_t oldest_frame_ns) {
  std::erase_if(newest_ns_, [&](const auto& entry) { return entry.second < oldest_frame_ns; });
}

}  // namespace vkvio::backend
