// SPDX-License-Identifier: BSD-3-Clause
// The backend thread's two inputs, IMU samples and frontend results, behind one lock so that it
// can wait for either. It takes IMU whenever some is there, also while it waits for a frame, so
// a producer that runs ahead with IMU (a 1 kHz IMU, a slow backend) never blocks on a full IMU
// queue while the backend waits for the frame that producer has not pushed yet.
// The producer also announces each frame in the IMU stream (FrameComing) right after the IMU it
// pushed for that frame: once the backend has taken the announcement, every sample that will ever
// cover the frame is in, and a frame the IMU does not reach can be dropped instead of waited for.
// Every blocking call has a timed form, so a caller can watch for a pipeline that stopped moving.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <variant>

#include "vkvio/core/error.hpp"
#include "vkvio/core/imu_sample.hpp"

namespace vkvio::odometry {

/// The frontend is about to track the frame at `t_ns` and has no IMU-predicted keypoints for it.
struct PredictionRequest {
  int64_t t_ns = 0;
};

/// The producer has pushed all the IMU it will push before the frame at `t_ns`.
struct FrameComing {
  int64_t t_ns = 0;
};

/// How a timed push ended.
enum class PushResult { Pushed, Closed, TimedOut };

/// `Frame` is what the frontend hands over per frame (observations plus bookkeeping).
template <typename Frame>
class BackendInbox {
 public:
  using Item = std::variant<ImuSample, FrameComing, PredictionRequest, Frame>;
  using Sensor = std::variant<ImuSample, FrameComing>;

  BackendInbox(std::size_t imu_capacity, std::size_t observation_capacity)
      : imu_capacity_(imu_capacity), observation_capacity_(observation_capacity) {
    VKVIO_ENSURE(imu_capacity > 0 && observation_capacity > 0, "capacities must be positive ({}, {})", imu_capacity,
                 observation_capacity);
  }

  /// Waits while the IMU queue is full; false once closed.
  bool push_imu(const ImuSample& sample) { return push_sensor_for(Sensor(sample), kForever) == PushResult::Pushed; }
  /// As push_imu, waiting at most `timeout` for room.
  PushResult push_imu_for(const ImuSample& sample, std::chrono::milliseconds timeout) {
    return push_sensor_for(Sensor(sample), timeout);
  }
  /// Announces a frame after its IMU (in the same queue, so in order with it).
  PushResult push_frame_coming_for(FrameComing coming, std::chrono::milliseconds timeout) {
    return push_sensor_for(Sensor(coming), timeout);
  }

  /// Waits while the observation queue is full; false once closed.
  bool push_frame(Frame frame) { return push_frame_for(frame, kForever) == PushResult::Pushed; }
  /// As push_frame, waiting at most `timeout`; `frame` is moved from only when pushed.
  PushResult push_frame_for(Frame& frame, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!space_.wait_for(lock, timeout, [&] { return closed_ || observations_.size() < observation_capacity_; })) {
      return PushResult::TimedOut;
    }
    if (closed_) return PushResult::Closed;
    observations_.push_back(std::move(frame));
    ready_.notify_all();
    return PushResult::Pushed;
  }

  /// Posts a prediction request only if the backend is not working on a frame right now (it waits
  /// for input, or takes IMU and frame announcements, which are quick), so that the answer comes at
  /// once (it takes the IMU queued before it first); true when posted. A backend busy with a frame
  /// is not asked: the frontend would wait for a whole frame of it. (Asking only a blocked backend
  /// lost the race to each frame's announcement whenever the machine was slow: under ASan 1 of 15
  /// paced frames got a prediction.)
  bool request_prediction_if_idle(int64_t t_ns) {
    std::lock_guard lock(mutex_);
    if (closed_ || (waiting_ == 0 && frame_in_hand_)) return false;
    request_ = PredictionRequest{t_ns};
    ready_.notify_all();
    return true;
  }

  /// The next input: IMU (and frame announcements), then a prediction request, then observations (only if
  /// `accept_observations`). Nothing when the inbox is closed and holds nothing that may be returned.
  std::optional<Item> pop(bool accept_observations) {
    std::unique_lock lock(mutex_);
    // Back for input: done with the frame popped last, unless it still holds one for its IMU (it
    // runs that frame as soon as the IMU comes, so a request is only answered at once while the
    // consumer waits below).
    frame_in_hand_ = !accept_observations;
    const auto has_input = [&] {
      return !imu_.empty() || request_.has_value() || (accept_observations && !observations_.empty());
    };
    if (!has_input() && !closed_) {
      ++waiting_;
      ready_.wait(lock, [&] { return closed_ || has_input(); });
      --waiting_;
    }
    std::optional<Item> item;
    if (!imu_.empty()) {
      std::visit([&](const auto& sensor) { item.emplace(sensor); }, imu_.front());
      imu_.pop_front();
    } else if (request_) {
      item.emplace(*request_);
      request_.reset();
      return item;
    } else if (accept_observations && !observations_.empty()) {
      item.emplace(std::move(observations_.front()));
      observations_.pop_front();
      frame_in_hand_ = true;
    }
    if (item) space_.notify_all();
    return item;
  }

  /// An IMU sample or frame announcement if one is queued; never waits.
  std::optional<Sensor> try_pop_sensor() {
    std::lock_guard lock(mutex_);
    if (imu_.empty()) return std::nullopt;
    Sensor s = imu_.front();
    imu_.pop_front();
    space_.notify_all();
    return s;
  }

  /// Removes and returns all queued frames but the newest (Basalt's vio_enforce_realtime).
  std::deque<Frame> take_stale_frames() {
    std::lock_guard lock(mutex_);
    std::deque<Frame> stale;
    while (observations_.size() > 1) {
      stale.push_back(std::move(observations_.front()));
      observations_.pop_front();
    }
    if (!stale.empty()) space_.notify_all();
    return stale;
  }

  /// No more input will come: pops drain what is left, pushes fail.
  void close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    ready_.notify_all();
    space_.notify_all();
  }

 private:
  static constexpr std::chrono::milliseconds kForever{std::chrono::hours(24 * 365)};

  PushResult push_sensor_for(Sensor sensor, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!space_.wait_for(lock, timeout, [&] { return closed_ || imu_.size() < imu_capacity_; })) {
      return PushResult::TimedOut;
    }
    if (closed_) return PushResult::Closed;
    imu_.push_back(sensor);
    ready_.notify_all();
    return PushResult::Pushed;
  }

  const std::size_t imu_capacity_;
  const std::size_t observation_capacity_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::condition_variable space_;
  std::deque<Sensor> imu_;  ///< IMU samples and frame announcements, in push order
  std::deque<Frame> observations_;
  std::optional<PredictionRequest> request_;
  int waiting_ = 0;             ///< consumers blocked in pop() for lack of input
  bool frame_in_hand_ = false;  ///< the last pop() returned a frame and its consumer has not come back
  bool closed_ = false;
};

}  // namespace vkvio::odometry
