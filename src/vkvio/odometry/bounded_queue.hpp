// SPDX-License-Identifier: BSD-3-Clause
// A small blocking FIFO with a capacity, for the hand-offs between the odometry threads.
// close() ends it instead of a sentinel element: consumers drain what is left, then get nothing.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

#include "vkvio/core/error.hpp"

namespace vkvio::odometry {

template <typename T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) {
    VKVIO_ENSURE(capacity > 0, "queue capacity must be positive (got {})", capacity);
  }

  /// Waits while the queue is full. Returns false (and drops `value`) once the queue is closed.
  bool push(T value) {
    std::unique_lock lock(mutex_);
    not_full_.wait(lock, [&] { return closed_ || items_.size() < capacity_; });
    if (closed_) return false;
    items_.push_back(std::move(value));
    not_empty_.notify_one();
    return true;
  }

  /// As push(), waiting at most `timeout` for room: true when pushed (then `value` is moved
  /// from), false when closed or timed out (`value` untouched; `timed_out` tells which).
  bool push_for(T& value, std::chrono::milliseconds timeout, bool& timed_out) {
    std::unique_lock lock(mutex_);
    timed_out = !not_full_.wait_for(lock, timeout, [&] { return closed_ || items_.size() < capacity_; });
    if (timed_out || closed_) return false;
    items_.push_back(std::move(value));
    not_empty_.notify_one();
    return true;
  }

  /// Waits for an element; nothing once the queue is closed and empty.
  std::optional<T> pop() {
    std::unique_lock lock(mutex_);
    not_empty_.wait(lock, [&] { return closed_ || !items_.empty(); });
    return take_front();
  }

  /// Never waits.
  std::optional<T> try_pop() {
    std::lock_guard lock(mutex_);
    return take_front();
  }

  /// Removes every element but the newest (a real-time consumer that fell behind); returns how
  /// many were dropped.
  std::size_t drop_all_but_newest() {
    std::lock_guard lock(mutex_);
    const std::size_t dropped = items_.empty() ? 0 : items_.size() - 1;
    while (items_.size() > 1) items_.pop_front();
    if (dropped > 0) not_full_.notify_all();
    return dropped;
  }

  /// Ends the queue: pushes fail, pops drain what is left and then return nothing.
  void close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

  [[nodiscard]] std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  std::optional<T> take_front() {
    std::optional<T> value;
    if (items_.empty()) return value;
    value.emplace(std::move(items_.front()));
    items_.pop_front();
    not_full_.notify_one();
    return value;
  }

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
  std::deque<T> items_;
  bool closed_ = false;
};

}  // namespace vkvio::odometry
