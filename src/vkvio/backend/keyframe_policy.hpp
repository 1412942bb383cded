// SPDX-License-Identifier: BSD-3-Clause
// When to take a keyframe and which keyframes to marginalise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <set>

namespace vkvio::backend {

/// connected0 / (connected0 + unconnected0) < thresh and frames_after_kf > min_frames_after_kf.
bool should_take_keyframe(int connected_cam0, int unconnected_cam0, int frames_after_kf, double new_kf_keypoints_thresh,
                          int min_frames_after_kf);

struct KeyframeMarginalizationInput {
  std::set<int64_t> kf_ids;                      ///< every keyframe of the window
  std::set<int64_t> removable;                   ///< keyframes whose pose may be dropped now
  std::map<int64_t, Eigen::Vector3d> positions;  ///< p_world_imu of each keyframe
  std::map<int64_t, int> num_points_connected;   ///< this frame's observations per host keyframe
  std::map<int64_t, int> num_points_kf;          ///< landmarks created in each keyframe
  int max_kfs = 7;
  double kf_marg_feature_ratio = 0.1;
};

/// Removes keyframes until at most max_kfs remain: first the oldest one (except the newest two)
/// with few connected points, else the one with the smallest DSO-style distance score.
std::set<int64_t> select_keyframes_to_marginalize(const KeyframeMarginalizationInput& in);

}  // namespace vkvio::backend
