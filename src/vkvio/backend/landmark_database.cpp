// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/landmark_database.hpp"

#include <limits>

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
    // Observations are ordered by frame: each removed frame's are one range, found by two
    // look-ups instead of a set look-up per observation (a serial walk over the whole window).
    for (const int64_t t_ns : frames_removed) {
      lm.obs.erase(lm.obs.lower_bound(FrameCamId{t_ns, std::numeric_limits<int>::min()}),
                   lm.obs.upper_bound(FrameCamId{t_ns, std::numeric_limits<int>::max()}));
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
