// SPDX-License-Identifier: BSD-3-Clause
// What the caller's thread waits on in threaded mode, under one lock: room among the frames in
// flight (max_frames_in_flight), a stage thread that has returned, a thread that failed; and the
// first error a thread stopped with, which finish() rethrows.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <optional>

namespace vkvio::odometry {

class StageSignals {
 public:
  enum class Stage { Frontend, Backend };

  /// Waits up to `slice` for fewer than `max` frames in flight and counts one more: true when
  /// counted, false when a thread failed, none when the slice ran out.
  std::optional<bool> enter_flight_for(std::size_t max, std::chrono::milliseconds slice) {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, slice, [&] { return failed_ || in_flight_ < max; })) return std::nullopt;
    if (failed_) return false;
    ++in_flight_;
    return true;
  }
  /// A frame's result is out.
  void leave_flight() {
    {
      std::lock_guard lock(mutex_);
      --in_flight_;
    }
    changed_.notify_all();
  }
  [[nodiscard]] std::size_t in_flight() const {
    std::lock_guard lock(mutex_);
    return in_flight_;
  }

  /// The stage's thread has returned.
  void mark_done(Stage stage) {
    {
      std::lock_guard lock(mutex_);
      (stage == Stage::Frontend ? frontend_done_ : backend_done_) = true;
    }
    changed_.notify_all();
  }
  /// Waits up to `slice` for mark_done(stage); true once done.
  bool wait_done_for(Stage stage, std::chrono::milliseconds slice) {
    std::unique_lock lock(mutex_);
    const bool& done = stage == Stage::Frontend ? frontend_done_ : backend_done_;
    return changed_.wait_for(lock, slice, [&] { return done; });
  }

  /// Keeps `error` unless one came first.
  void keep_error(std::exception_ptr error) {
    std::lock_guard lock(error_mutex_);
    if (!error_) error_ = std::move(error);
  }
  /// A thread failed: wakes a producer waiting for room.
  void mark_failed() {
    {
      std::lock_guard lock(mutex_);
      failed_ = true;
    }
    changed_.notify_all();
  }
  /// Rethrows the first error kept, if any.
  void rethrow_error() const {
    std::lock_guard lock(error_mutex_);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t in_flight_ = 0;  ///< pushed (threaded), result not published yet
  bool failed_ = false;
  bool frontend_done_ = false;
  bool backend_done_ = false;
  mutable std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace vkvio::odometry
