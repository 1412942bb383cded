// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/keyframe_policy.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace vkvio::backend {

bool should_take_keyframe(int connected_cam0, int unconnected_cam0, int frames_after_kf, double new_kf_keypoints_thresh,
                          int min_frames_after_kf) {
  const int total = connected_cam0 + unconnected_cam0;
  // With no points at all the ratio is undefined; 0/0 compares false in Basalt, so no keyframe.
  if (total == 0) return false;
  const double ratio = static_cast<double>(connected_cam0) / static_cast<double>(total);
  return ratio < new_kf_keypoints_thresh && frames_after_kf > min_frames_after_kf;
}

std::set<int64_t> select_keyframes_to_marginalize(const KeyframeMarginalizationInput& in) {
  std::set<int64_t> selected;
  if (in.kf_ids.size() < 3) return selected;
  const auto find_or = [](const std::map<int64_t, int>& m, int64_t key) {
    const auto it = m.find(key);
    return it == m.end() ? 0 : it->second;
  };
  const int64_t newest_kf = *in.kf_ids.rbegin();
  const int64_t second_newest_kf = *std::next(in.kf_ids.rbegin());
  const Eigen::Vector3d p_latest = in.positions.at(newest_kf);

  while (in.kf_ids.size() - selected.size() > static_cast<std::size_t>(in.max_kfs)) {
    std::vector<int64_t> candidates;
    for (const int64_t kf : in.kf_ids) {
      if (kf == newest_kf || kf == second_newest_kf) continue;
      if (in.removable.count(kf) == 0 || selected.count(kf) != 0) continue;
      candidates.push_back(kf);
    }
    if (candidates.empty()) break;

    int64_t chosen = -1;
    for (const int64_t kf : candidates) {
      const int connected = find_or(in.num_points_connected, kf);
      const int created = find_or(in.num_points_kf, kf);
      if (connected == 0 || (created > 0 && static_cast<double>(connected) / created < in.kf_marg_feature_ratio)) {
        chosen = kf;
        break;
      }
    }
    if (chosen < 0) {
      double best_score = std::numeric_limits<double>::max();
      for (const int64_t k : candidates) {
        const Eigen::Vector3d& p_k = in.positions.at(k);
        double sum_inv = 0;
        for (const int64_t j : candidates) sum_inv += 1.0 / ((p_k - in.positions.at(j)).norm() + 1e-5);
        const double score = std::sqrt((p_k - p_latest).norm()) * sum_inv;
        if (score < best_score) {
          best_score = score;
          chosen = k;
        }
      }
    }
    selected.insert(chosen);
  }
  return selected;
}

}  // namespace vkvio::backend
