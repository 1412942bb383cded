// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/backend_step.hpp"

#include <fmt/core.h>

#include <chrono>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::odometry {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

BackendStep::BackendStep(const OdometryConfig& config, Odometry::EstimatorFactory make_estimator, Watchdog& watchdog)
    : config_(config), make_estimator_(std::move(make_estimator)), watchdog_(watchdog) {
  VKVIO_ENSURE(static_cast<bool>(make_estimator_), "odometry needs an estimator factory{}", "");
  estimator_ = make_estimator_();
  VKVIO_ENSURE(estimator_ != nullptr, "the estimator factory returned nothing{}", "");
  health_.reason = "waiting for the first frame";
}

void BackendStep::feed(const ImuSample& sample) {
  estimator_->add_imu(sample);
  if (first_imu_t_ns_ == INT64_MIN) first_imu_t_ns_ = sample.t_ns;
  estimator_imu_t_ns_ = sample.t_ns;
  watchdog_.backend_imu(sample.t_ns);
  imu_since_last_frame_.push_back(sample);
}

void BackendStep::run(FrameWork& work) {
  if (!work.to_backend) return;
  const int64_t t_ns = work.result.t_ns;
  // The estimator integrates from each frame to the next: the IMU must span the frame's time.
  std::string no_imu;
  if (first_imu_t_ns_ == INT64_MIN) {
    no_imu = "no IMU sample has come before it";
  } else if (first_imu_t_ns_ > t_ns) {
    no_imu = fmt::format("the IMU starts after it (first sample t_ns {}, {:.3f} s later)", first_imu_t_ns_,
                         ns_to_s(first_imu_t_ns_ - t_ns));
  } else if (estimator_imu_t_ns_ < t_ns) {
    no_imu = fmt::format("the IMU ends before it (last sample t_ns {})", estimator_imu_t_ns_);
  }
  if (!no_imu.empty()) {
    // A recording whose IMU stops a minute early would print a line per frame; the count is in
    // the results (and summary.json) anyway.
    constexpr std::size_t kListed = 5;
    if (++frames_without_imu_ <= kListed) {
      emit_warning(
          config_.on_warning,
          fmt::format("frame #{} (t_ns {}): {}: frame dropped{}", work.result.frame_index, t_ns, no_imu,
                      frames_without_imu_ == kListed ? " (further frames without IMU are counted, not listed)" : ""));
    }
    work.result.status = FrameStatus::DroppedNoImu;
    return;
  }
  watchdog_.backend_frame(work.result.frame_index, t_ns);
  watchdog_.backend_at(Watchdog::BackendStage::Estimating);
  const auto start = std::chrono::steady_clock::now();
  std::optional<backend::PoseEstimate> pose;
  try {
    pose = estimator_->add_frame(work.observations);
  } catch (const Error& e) {
    // As the Monado fork: a numerical failure resets the estimator instead of ending the run.
    emit_warning(config_.on_warning,
                 fmt::format("frame #{} (t_ns {}): the estimator failed ({}): reset, it starts again at the next frame",
                             work.result.frame_index, t_ns, e.what()));
    work.result.status = FrameStatus::BackendFailed;
    reset(fmt::format("estimator reset at t_ns {}: {}", t_ns, e.what()));
  }
  work.result.backend_ms = ms_since(start);
  while (!imu_since_last_frame_.empty() && imu_since_last_frame_.front().t_ns < t_ns) imu_since_last_frame_.pop_front();
  if (pose) {
    work.result.num_landmarks = pose->num_landmarks;
    work.result.is_keyframe = pose->is_keyframe;
    work.result.pose = std::move(pose);
    set_health({HealthState::Tracking, ""});
  }
  work.result.segment = segment_;
  watch_vision(work.result);
  if (work.result.status == FrameStatus::Processed) {
    if (work.result.pose) depth_guess_m_.store(estimator_->average_depth_m());
    last_observations_ = work.observations;
  }
}

void BackendStep::finish_result(FrameResult& result) const {
  // The backend's frames got their health in watch_vision(); the others get it here.
  if (result.status != FrameStatus::Processed && result.status != FrameStatus::BackendFailed) {
    result.health = classify_frame(result, config_.health, vision_started_, result.health_reason);
  }
  // A pose keeps the segment of the estimator that made it (set before any reset it caused).
  if (!result.pose) result.segment = segment_;
}

KeypointsPerCamera BackendStep::predict_from_last(int64_t t_ns, const ImuGaps& gaps) const {
  const auto& latest = last_observations_;
  if (latest && latest->t_ns < t_ns && !gaps.between(latest->t_ns, t_ns)) {
    return estimator_->predict_keypoints(*latest, t_ns);
  }
  return {};
}

Health BackendStep::health() const {
  std::lock_guard lock(health_mutex_);
  return health_;
}

void BackendStep::set_health(Health health) {
  std::lock_guard lock(health_mutex_);
  health_ = std::move(health);
}

void BackendStep::reset(const std::string& why) {
  estimator_ = make_estimator_();
  for (const ImuSample& s : imu_since_last_frame_) estimator_->add_imu(s);
  last_observations_.reset();
  lost_since_t_ns_ = INT64_MIN;
  vision_started_ = false;
  ++segment_;
  set_health({HealthState::Reinitialising, why});
}

void BackendStep::watch_vision(FrameResult& result) {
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
  emit_warning(config_.on_warning,
               fmt::format("frame #{} (t_ns {}): vision lost for {:.3f} s ({}): the estimator is re-initialised, "
                           "trajectory segment {} starts at the next pose",
                           result.frame_index, result.t_ns, ns_to_s(lost_ns), reason, segment_ + 1));
  reset(fmt::format("re-initialised at t_ns {} after vision was lost for {:.3f} s ({})", result.t_ns, ns_to_s(lost_ns),
                    reason));
}

}  // namespace vkvio::odometry
