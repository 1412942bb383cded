// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/landmark_database.hpp"

namespace vkvio::backend {

template <typename Scalar>
void LandmarkDatabase<Scalar>::remove_frames(const std::set<int64_t>& frames_removed,
                                             const std::set<int64_t>& hosts_removed) {
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    Landmark<Scalar>& lm = it->second;
    if (hosts_removed.count(lm.host.t_ns) != 0) {
      it = landmarks_.erase(it);
      continue;
    }
    for (auto obs_it = lm.obs.begin(); obs_it != lm.obs.end();) {
      obs_it = frames_removed.count(obs_it->first.t_ns) != 0 ? lm.obs.erase(obs_it) : std::next(obs_it);
    }
    it = lm.obs.size() < kMinNumObs ? landmarks_.erase(it) : std::next(it);
  }
}

template <typename Scalar>
std::size_t LandmarkDatabase<Scalar>::num_observations() const {
  std::size_t n = 0;
  for (const auto& [id, lm] : landmarks_) n += lm.obs.size();
  return n;
}

template class LandmarkDatabase<float>;
template class LandmarkDatabase<double>;

}  // namespace vkvio::backend
