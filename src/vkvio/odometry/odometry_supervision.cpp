// SPDX-License-Identifier: BSD-3-Clause
// The pipeline watching itself: the watchdog's report of a stage that stopped moving, and the
// estimator starting again after a failure or when vision stays lost.
#include "vkvio/odometry/odometry.hpp"

#include <fmt/core.h>

#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::odometry {

void Odometry::raise_watchdog(const char* what) {
  std::string frontend;
  switch (frontend_stage_.load()) {
    case FrontendStage::WaitingForFrame: frontend = "the frontend waits for a frame"; break;
    case FrontendStage::Tracking:
      frontend = fmt::format("the frontend is tracking frame #{}", frontend_frame_index_.load());
      break;
    case FrontendStage::HandingOver:
      frontend = fmt::format("the frontend waits for the backend to take frame #{}", frontend_frame_index_.load());
      break;
  }
  std::string backend;
  const int64_t imu_t_ns = backend_imu_t_ns_.load();
  const std::string last_imu = imu_t_ns == INT64_MIN ? std::string("none yet") : fmt::format("t_ns {}", imu_t_ns);
  switch (backend_stage_.load()) {
    case BackendStage::WaitingForInput:
      backend = fmt::format("the backend waits for input (last IMU {})", last_imu);
      break;
    case BackendStage::WaitingForImu:
      backend = fmt::format("the backend waits for IMU to reach t_ns {} of frame #{} (last IMU {})",
                            backend_frame_t_ns_.load(), backend_frame_index_.load(), last_imu);
      break;
    case BackendStage::Estimating:
      backend = fmt::format("the backend is running the estimator on frame #{} (t_ns {})", backend_frame_index_.load(),
                            backend_frame_t_ns_.load());
      break;
  }
  std::size_t in_flight = 0;
  {
    std::lock_guard lock(flight_mutex_);
    in_flight = frames_in_flight_;
  }
  const Error error(fmt::format("pipeline watchdog: no progress for {:g} s while the caller waits {}: {}; {}{}",
                                static_cast<double>(config_.watchdog_timeout.count()) * 1e-3, what, backend, frontend,
                                config_.max_frames_in_flight > 0 ? fmt::format("; {} frames in flight", in_flight) : ""));
  fail_thread(std::make_exception_ptr(error));  // closes every queue: the threads return
  finished_ = true;
  join_threads();
  std::lock_guard lock(error_mutex_);
  std::rethrow_exception(thread_error_);  // the first error: this one unless a thread failed before
}

void Odometry::reset_estimator(const std::string& why) {
  estimator_ = make_estimator_();
  for (const ImuSample& s : imu_since_last_frame_) estimator_->add_imu(s);
  last_backend_observations_.reset();
  lost_since_t_ns_ = INT64_MIN;
  vision_started_ = false;
  ++segment_;
  std::lock_guard lock(results_mutex_);
  health_ = {HealthState::Reinitialising, why};
}

void Odometry::watch_vision(FrameResult& result) {
  result.health = classify_frame(result, config_.health, vision_started_, result.health_reason);
  const FrameHealth health = result.health;
  const std::string& reason = result.health_reason;
  if (health == FrameHealth::Ok || health == FrameHealth::Degraded) {
    lost_since_t_ns_ = INT64_MIN;
    vision_started_ = true;
    return;
  }
  if (health != FrameHealth::Lost || result.status != FrameStatus::Processed) return;
  if (lost_since_t_ns_ == INT64_MIN) lost_since_t_ns_ = result.t_ns;
  const int64_t lost_ns = result.t_ns - lost_since_t_ns_;
  if (config_.health.reinit_after_lost_ns <= 0 || lost_ns < config_.health.reinit_after_lost_ns) return;
  // An estimator that drifted on the IMU alone for this long is worse than a fresh start: as after
  // a failure, it starts again at the next frame, and the trajectory marks the break.
  warn(fmt::format("frame #{} (t_ns {}): vision lost for {:.3f} s ({}): the estimator is re-initialised, "
                   "trajectory segment {} starts at the next pose",
                   result.frame_index, result.t_ns, ns_to_s(lost_ns), reason, segment_ + 1));
  reset_estimator(fmt::format("re-initialised at t_ns {} after vision was lost for {:.3f} s ({})", result.t_ns,
                              ns_to_s(lost_ns), reason));
}

}  // namespace vkvio::odometry
