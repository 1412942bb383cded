// SPDX-License-Identifier: BSD-3-Clause
// The backend step: the estimator and what it needs around it. It keeps the IMU the estimator
// holds since the last processed frame (so a reset estimator can be fed again), drops a frame the
// IMU does not cover, resets the estimator after a numerical failure or when vision stays lost
// (a new trajectory segment), and keeps the backend's depth guess and the pipeline's health.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/odometry/frame_work.hpp"
#include "vkvio/odometry/imu_gaps.hpp"
#include "vkvio/odometry/odometry.hpp"
#include "vkvio/odometry/watchdog.hpp"

namespace vkvio::odometry {

class BackendStep {
 public:
  /// Makes the first estimator (throws vkvio::Error when the factory is empty or returns none).
  /// `config` and `watchdog` must outlive the step.
  BackendStep(const OdometryConfig& config, Odometry::EstimatorFactory make_estimator, Watchdog& watchdog);

  /// Hands one IMU sample to the estimator.
  void feed(const ImuSample& sample);
  /// The producer has pushed all the IMU it will push before the frame at `t_ns`.
  void announced(int64_t t_ns) { imu_announced_t_ns_ = std::max(imu_announced_t_ns_, t_ns); }
  /// Whether `work` can run now: it is not for the estimator, the IMU reaches it, or the IMU that
  /// was announced for it did not (run() then drops it).
  [[nodiscard]] bool ready(const FrameWork& work) const {
    return !work.to_backend || estimator_imu_t_ns_ >= work.result.t_ns || imu_announced_t_ns_ >= work.result.t_ns;
  }
  /// Time of the newest sample the estimator holds.
  [[nodiscard]] int64_t imu_t_ns() const { return estimator_imu_t_ns_; }

  /// Runs the estimator on a frame for the backend whose IMU it holds, or drops it when the IMU
  /// does not cover it; sets the result's pose, health and segment. A frame not for the backend
  /// passes untouched. Frames not run here get their health in finish_result().
  void run(FrameWork& work);
  /// The health and segment of a frame that did not reach the estimator.
  void finish_result(FrameResult& result) const;

  /// IMU-predicted positions of `latest`'s keypoints at `t_ns`.
  [[nodiscard]] KeypointsPerCamera predict(const FrameObservations& latest, int64_t t_ns) const {
    return estimator_->predict_keypoints(latest, t_ns);
  }
  /// As predict(), from the last frame the estimator processed; no point when there is none
  /// before `t_ns` or an IMU gap lies between.
  [[nodiscard]] KeypointsPerCamera predict_from_last(int64_t t_ns, const ImuGaps& gaps) const;

  /// The estimator's average landmark depth after its last pose; 0 = none yet. Any thread.
  [[nodiscard]] double depth_guess_m() const { return depth_guess_m_.load(); }
  /// Any thread.
  [[nodiscard]] Health health() const;

 private:
  /// A new estimator, fed the IMU kept since the last frame; the next pose starts a new segment.
  void reset(const std::string& why);
  /// Sets the frame's health, counts how long vision has been lost and resets the estimator once
  /// it is too long.
  void watch_vision(FrameResult& result);
  void set_health(Health health);

  const OdometryConfig& config_;
  Odometry::EstimatorFactory make_estimator_;
  Watchdog& watchdog_;
  std::unique_ptr<backend::VioEstimator> estimator_;

  int64_t estimator_imu_t_ns_ = INT64_MIN;
  int64_t first_imu_t_ns_ = INT64_MIN;
  /// Newest frame the producer announced: every sample it will push before that frame has been
  /// taken, so a frame up to this time that the IMU does not reach never will be.
  int64_t imu_announced_t_ns_ = INT64_MIN;
  std::deque<ImuSample> imu_since_last_frame_;
  std::optional<FrameObservations> last_observations_;  ///< of the last frame processed
  std::size_t frames_without_imu_ = 0;                  ///< dropped as DroppedNoImu so far
  int64_t lost_since_t_ns_ = INT64_MIN;                 ///< first frame of the current run of lost frames
  bool vision_started_ = false;                         ///< a frame since the last (re)initialisation had vision
  int segment_ = 0;
  std::atomic<double> depth_guess_m_{0.0};

  mutable std::mutex health_mutex_;
  Health health_;
};

}  // namespace vkvio::odometry
