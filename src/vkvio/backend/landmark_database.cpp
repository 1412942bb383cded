// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/landmark_database.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <limits>
#include <vector>

namespace vkvio::backend {
namespace {

/// Landmarks per task of remove_frames(): a landmark's erasure is ~0.5 µs, so smaller tasks
/// would cost more in scheduling than they carry.
constexpr std::size_t kRemoveGrain = 16;

}  // namespace

template <typename Scalar>
void LandmarkDatabase<Scalar>::remove_frames(const std::set<int64_t>& frames_removed,
                                             const std::set<int64_t>& hosts_removed) {
  // The observations' erasure (two look-ups and a range of frees per landmark and frame, ~0.1 ms
  // a marginalisation on one thread) is independent per landmark, so it runs in parallel; the
  // landmark map itself is only changed afterwards, in one serial walk in key order.
  std::vector<typename LandmarkMap::iterator> its;
  its.reserve(landmarks_.size());
  for (auto it = landmarks_.begin(); it != landmarks_.end(); ++it) its.push_back(it);
  std::vector<std::uint8_t> drop(its.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, its.size(), kRemoveGrain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        Landmark<Scalar>& lm = its[i]->second;
                        if (hosts_removed.count(lm.host.t_ns) != 0) {
                          drop[i] = 1;
                          continue;
                        }
                        // Observations are ordered by frame: each removed frame's are one range,
                        // found by two look-ups instead of a set look-up per observation.
                        for (const int64_t t_ns : frames_removed) {
                          lm.obs.erase(lm.obs.lower_bound(FrameCamId{t_ns, std::numeric_limits<int>::min()}),
                                       lm.obs.upper_bound(FrameCamId{t_ns, std::numeric_limits<int>::max()}));
                        }
                        drop[i] = lm.obs.size() < kMinNumObs ? 1 : 0;
                      }
                    });
  for (std::size_t i = 0; i < its.size(); ++i) {
    if (drop[i] != 0) landmarks_.erase(its[i]);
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
