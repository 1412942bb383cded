// SPDX-License-Identifier: BSD-3-Clause
// IMU-gap bridging: the estimator integrates across a gap in the IMU stream (as Basalt), but no
// IMU-predicted keypoints are made across one. One held sample standing for a whole gap says
// little about the motion in it, and a wrong KLT start is worse than none (measured: 1 s gap,
// 1.8 m ATE with predictions, 1.3 cm without). The input gate records the gaps on the caller's
// thread; the frontend and backend steps ask across threads.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>
#include <utility>

namespace vkvio::odometry {

class ImuGaps {
 public:
  /// A gap from the last sample before (`before_t_ns`) to the first after; the newest 16 are kept.
  void record(int64_t before_t_ns, int64_t after_t_ns) {
    std::lock_guard lock(mutex_);
    gaps_ns_.emplace_back(before_t_ns, after_t_ns);
    if (gaps_ns_.size() > kKept) gaps_ns_.pop_front();
  }
  /// Whether a recorded gap overlaps (from_t_ns, to_t_ns).
  [[nodiscard]] bool between(int64_t from_t_ns, int64_t to_t_ns) const {
    std::lock_guard lock(mutex_);
    for (const auto& [before, after] : gaps_ns_) {
      if (before < to_t_ns && after > from_t_ns) return true;
    }
    return false;
  }

 private:
  static constexpr std::size_t kKept = 16;
  mutable std::mutex mutex_;
  std::deque<std::pair<int64_t, int64_t>> gaps_ns_;  ///< newest last
};

}  // namespace vkvio::odometry
