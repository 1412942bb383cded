// SPDX-License-Identifier: BSD-3-Clause
// IMU-predicted keypoint positions handed from the backend to the frontend (threaded mode), and
// the IMU gaps across which none are made.
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {
namespace {

bool has_any(const KeypointsPerCamera& keypoints) {
  for (const auto& cam : keypoints) {
    if (!cam.empty()) return true;
  }
  return false;
}

}  // namespace

bool Odometry::gap_between(int64_t from_t_ns, int64_t to_t_ns) {
  // One held sample standing for a whole gap says little about the motion in it, and a wrong
  // KLT start is worse than none (measured: 1 s gap, 1.8 m ATE with predictions, 1.3 cm without).
  std::lock_guard lock(prediction_mutex_);
  for (const auto& [before, after] : imu_gaps_ns_) {
    if (before < to_t_ns && after > from_t_ns) return true;
  }
  return false;
}

void Odometry::publish_prediction(const FrameObservations& latest) {
  int64_t target_t_ns = 0;
  {
    std::lock_guard lock(prediction_mutex_);
    if (queued_frame_times_ns_.empty()) return;  // the frontend has nothing queued to predict for
    target_t_ns = queued_frame_times_ns_.front();
  }
  if (gap_between(latest.t_ns, target_t_ns)) return;
  // The IMU up to that frame is usually queued already (it is pushed before the frame).
  while (estimator_imu_t_ns_ < target_t_ns) {
    const auto sensor = inbox_->try_pop_sensor();
    if (!sensor) break;
    ++progress_;
    if (const auto* sample = std::get_if<ImuSample>(&*sensor)) {
      feed_estimator(*sample);
    } else {
      imu_announced_t_ns_ = std::max(imu_announced_t_ns_, std::get<FrameComing>(*sensor).t_ns);
    }
  }
  KeypointsPerCamera keypoints = estimator_->predict_keypoints(latest, target_t_ns);
  std::lock_guard lock(prediction_mutex_);
  prediction_target_t_ns_ = target_t_ns;
  prediction_ = std::move(keypoints);
}

void Odometry::answer_prediction_request(int64_t t_ns) {
  KeypointsPerCamera keypoints;
  const auto& latest = last_backend_observations_;
  if (latest && latest->t_ns < t_ns && !gap_between(latest->t_ns, t_ns)) {
    keypoints = estimator_->predict_keypoints(*latest, t_ns);
  }
  {
    std::lock_guard lock(prediction_mutex_);
    prediction_answered_t_ns_ = t_ns;
    if (has_any(keypoints)) {
      prediction_target_t_ns_ = t_ns;
      prediction_ = std::move(keypoints);
    }
  }
  prediction_cv_.notify_all();
}

std::optional<KeypointsPerCamera> Odometry::take_prediction(int64_t t_ns, bool wanted) {
  std::unique_lock lock(prediction_mutex_);
  if (!queued_frame_times_ns_.empty()) queued_frame_times_ns_.pop_front();
  if (!config_.predict_keypoints || !wanted) return std::nullopt;
  if (prediction_target_t_ns_ != t_ns) {
    lock.unlock();
    if (!inbox_->request_prediction_if_idle(t_ns)) return std::nullopt;
    lock.lock();
    // The idle backend answers within a prediction's time (well under a millisecond); the limit
    // only guards against a backend that took a frame just before the request.
    prediction_cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return prediction_answered_t_ns_ >= t_ns; });
    if (prediction_target_t_ns_ != t_ns) return std::nullopt;
  }
  prediction_target_t_ns_ = -1;
  KeypointsPerCamera keypoints = std::move(prediction_);
  prediction_ = {};
  if (!has_any(keypoints)) return std::nullopt;
  return keypoints;
}

}  // namespace vkvio::odometry
