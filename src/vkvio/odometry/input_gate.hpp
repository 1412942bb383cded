// SPDX-License-Identifier: BSD-3-Clause
// The input gate, on the caller's thread: what the producer pushes is checked before the pipeline
// sees it. A non-finite or non-increasing IMU sample is rejected, a gap in the IMU is reported (and
// recorded for the prediction), a frame not after the previous one is dropped; each with a warning
// naming the sample or frame.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/odometry/imu_gaps.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {

class InputGate {
 public:
  /// Uses config.imu_gap_warning_ns, imu_source and on_warning; both must outlive the gate.
  InputGate(const OdometryConfig& config, ImuGaps& gaps) : config_(config), gaps_(gaps) {}

  /// False for a sample that is rejected (warned); a gap before an accepted one is warned and
  /// recorded in the gaps.
  bool accept_imu(const ImuSample& sample);
  /// False for a frame not after the previous accepted one (warned).
  bool accept_frame(const FrameSet& frames);
  [[nodiscard]] std::size_t rejected_imu() const { return rejected_imu_.load(); }

 private:
  const OdometryConfig& config_;
  ImuGaps& gaps_;
  std::size_t imu_count_ = 0;
  int64_t last_imu_t_ns_ = INT64_MIN;
  int64_t last_frame_t_ns_ = INT64_MIN;
  std::atomic<std::size_t> rejected_imu_{0};  ///< read from any thread
};

}  // namespace vkvio::odometry
