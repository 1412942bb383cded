// SPDX-License-Identifier: BSD-3-Clause
// Square-root marginalisation of the oldest states and surplus keyframes.
#pragma once

#include <map>
#include <set>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/sliding_window.hpp"

namespace vkvio::backend {

struct MarginalizationInput {
  std::map<int64_t, int> num_points_connected;  ///< this frame's observations per host keyframe
  std::map<int64_t, int> num_points_kf;         ///< landmarks created per keyframe
  std::set<KeypointId> lost_landmarks;          ///< not observed in the newest frame
};

struct MarginalizationResult {
  bool marginalized = false;
  std::set<int64_t> frames_removed;     ///< frames no longer in the window at all
  std::set<int64_t> keyframes_removed;  ///< keyframes whose pose was marginalised
  int num_landmarks = 0;                ///< landmarks marginalised (blocks in the stacked system)
  // Wall time of the phases (ms).
  double linearize_ms = 0;  ///< landmark blocks of the marginalised landmarks
  double stack_ms = 0;      ///< the stacked [J | r] of blocks, IMU factors and prior
  double qr_ms = 0;         ///< square-root marginalisation (Householder QR), the part not hidden behind the update
  double update_ms = 0;     ///< window and landmark bookkeeping, beside the QR
};

/// Does nothing unless |frame_poses| > max_kfs or |frame_states| ≥ max_states.
template <typename Scalar>
MarginalizationResult marginalize_window(SlidingWindow<Scalar>& window, const BackendConfig& config,
                                         const MarginalizationInput& input);

}  // namespace vkvio::backend
