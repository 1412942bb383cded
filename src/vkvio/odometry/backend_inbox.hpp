// SPDX-License-Identifier: BSD-3-Clause
// The backend thread's two inputs, IMU samples and frontend results, behind one lock so that it
// can wait for either. It takes IMU whenever some is there, also while it waits for a frame, so
// a producer that runs ahead with IMU (a 1 kHz IMU, a slow backend) never blocks on a full IMU
// queue while the backend waits for the frame that producer has not pushed yet.
#pragma once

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

/// `Frame` is what the frontend hands over per frame (observations plus bookkeeping).
template <typename Frame>
class BackendInbox {
 public:
  using Item = std::variant<ImuSample, PredictionRequest, Frame>;

  BackendInbox(std::size_t imu_capacity, std::size_t observation_capacity)
      : imu_capacity_(imu_capacity), observation_capacity_(observation_capacity) {
    VKVIO_ENSURE(imu_capacity > 0 && observation_capacity > 0, "capacities must be positive ({}, {})",
                 imu_capacity, observation_capacity);
  }

  /// Waits while the IMU queue is full; false once closed.
  bool push_imu(const ImuSample& sample) {
    std::unique_lock lock(mutex_);
    space_.wait(lock, [&] { return closed_ || imu_.size() < imu_capacity_; });
    if (closed_) return false;
    imu_.push_back(sample);
    ready_.notify_all();
    return true;
  }

  /// Waits while the observation queue is full; false once closed.
  bool push_frame(Frame frame) {
    std::unique_lock lock(mutex_);
    space_.wait(lock, [&] { return closed_ || observations_.size() < observation_capacity_; });
    if (closed_) return false;
    observations_.push_back(std::move(frame));
    ready_.notify_all();
    return true;
  }

  /// Posts a prediction request only if the backend is waiting for input right now, so that the
  /// answer comes at once (it takes the IMU queued before it first); true when posted. A busy
  /// backend is not asked: the frontend would wait for a whole frame of it.
  bool request_prediction_if_idle(int64_t t_ns) {
    std::lock_guard lock(mutex_);
    if (closed_ || waiting_ == 0) return false;
    request_ = PredictionRequest{t_ns};
    ready_.notify_all();
    return true;
  }

  /// The next input: IMU, then a prediction request, then observations (only if
  /// `accept_observations`). Nothing when the inbox is closed and holds nothing that may be returned.
  std::optional<Item> pop(bool accept_observations) {
    std::unique_lock lock(mutex_);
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
      item.emplace(imu_.front());
      imu_.pop_front();
    } else if (request_) {
      item.emplace(*request_);
      request_.reset();
      return item;
    } else if (accept_observations && !observations_.empty()) {
      item.emplace(std::move(observations_.front()));
      observations_.pop_front();
    }
    if (item) space_.notify_all();
    return item;
  }

  /// An IMU sample if one is queued; never waits.
  std::optional<ImuSample> try_pop_imu() {
    std::lock_guard lock(mutex_);
    if (imu_.empty()) return std::nullopt;
    ImuSample s = imu_.front();
    imu_.pop_front();
    space_.notify_all();
    return s;
  }

  /// Removes and returns all queued frames but the newest (spec B.1 vio_enforce_realtime).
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
  const std::size_t imu_capacity_;
  const std::size_t observation_capacity_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::condition_variable space_;
  std::deque<ImuSample> imu_;
  std::deque<Frame> observations_;
  std::optional<PredictionRequest> request_;
  int waiting_ = 0;  ///< consumers blocked in pop() for lack of input
  bool closed_ = false;
};

}  // namespace vkvio::odometry
