// SPDX-License-Identifier: BSD-3-Clause
// Which tracks' observations the marginalisation prior already holds, so that a track whose
// landmark was marginalised is not triangulated again from the same pixels.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "vkvio/core/observations.hpp"

namespace vkvio::backend {

/// A landmark is marginalised when its host keyframe leaves the window (or it is lost), but its
/// track goes on in the frontend under the same id, and the older keyframes that observed it stay
/// in the window. Triangulated again at the next keyframe from every observation of the id in the
/// window, those keyframes' pixels would count twice: once inside the prior, once as residuals.
/// On a slow sequence whose keyframes stay in the window for hundreds of frames (V201: 30 of a
/// keyframe's ~90 new landmarks, with ~350 observations) that overconfident block moved the
/// newest pose by 3–4 mm at each such keyframe. This log keeps, per id, the time up to which its
/// observations are in the prior; triangulation takes only newer ones.
class PriorObservations {
 public:
  /// `ids` were marginalised while the newest frame was `t_ns`: their observations up to it are in the
  /// prior (or, the newest states' few, dropped), none newer.
  void record(const std::vector<KeypointId>& ids, int64_t t_ns);
  /// Observations of `id` at or before this time are in the prior; INT64_MIN when none are.
  [[nodiscard]] int64_t newest_in_prior_ns(KeypointId id) const;
  /// Forgets ids whose prior observations are all older than `oldest_frame_ns` (no frame of the
  /// window has them any more), so that the log stays the window's size.
  void forget_before(int64_t oldest_frame_ns);
  [[nodiscard]] std::size_t size() const { return newest_ns_.size(); }

 private:
  std::map<KeypointId, int64_t> newest_ns_;
};

}  // namespace vkvio::backend
