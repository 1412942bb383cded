// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/prediction_mailbox.hpp"

#include <utility>

namespace vkvio::odometry {
namespace {

bool has_any(const KeypointsPerCamera& keypoints) {
  for (const auto& cam : keypoints) {
    if (!cam.empty()) return true;
  }
  return false;
}

}  // namespace

void PredictionMailbox::frame_queued(int64_t t_ns) {
  std::lock_guard lock(mutex_);
  queued_frame_times_ns_.push_back(t_ns);
}

std::optional<int64_t> PredictionMailbox::next_target() const {
  std::lock_guard lock(mutex_);
  if (queued_frame_times_ns_.empty()) return std::nullopt;
  return queued_frame_times_ns_.front();
}

void PredictionMailbox::post(int64_t target_t_ns, KeypointsPerCamera keypoints) {
  std::lock_guard lock(mutex_);
  target_t_ns_ = target_t_ns;
  prediction_ = std::move(keypoints);
}

void PredictionMailbox::answer(int64_t t_ns, KeypointsPerCamera keypoints) {
  {
    std::lock_guard lock(mutex_);
    answered_t_ns_ = t_ns;
    if (has_any(keypoints)) {
      target_t_ns_ = t_ns;
      prediction_ = std::move(keypoints);
    }
  }
  changed_.notify_all();
}

void PredictionMailbox::frame_published() {
  {
    std::lock_guard lock(mutex_);
    ++published_;
  }
  changed_.notify_all();
}

bool PredictionMailbox::wait_published(std::size_t count) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return closed_ || published_ >= count; });
  return !closed_;
}

void PredictionMailbox::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

std::optional<KeypointsPerCamera> PredictionMailbox::take(int64_t t_ns, bool wanted,
                                                          const std::function<bool(int64_t)>& ask, bool patient) {
  std::unique_lock lock(mutex_);
  if (!queued_frame_times_ns_.empty()) queued_frame_times_ns_.pop_front();
  if (!wanted) return std::nullopt;
  if (target_t_ns_ != t_ns) {
    lock.unlock();
    if (!ask(t_ns)) return std::nullopt;
    lock.lock();
    const auto answered = [&] { return closed_ || answered_t_ns_ >= t_ns; };
    if (patient) {
      changed_.wait(lock, answered);
    } else {
      // The idle backend answers within a prediction's time (well under a millisecond); the limit
      // only guards against a backend that took a frame just before the request.
      changed_.wait_for(lock, std::chrono::milliseconds(50), answered);
    }
    if (target_t_ns_ != t_ns) return std::nullopt;
  }
  target_t_ns_ = -1;
  KeypointsPerCamera keypoints = std::move(prediction_);
  prediction_ = {};
  if (!has_any(keypoints)) return std::nullopt;
  return keypoints;
}

}  // namespace vkvio::odometry
