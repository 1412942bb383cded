// SPDX-License-Identifier: BSD-3-Clause
// The watchdog of the threaded pipeline: every stage bumps one progress counter when it moves and
// says what it is doing; a caller that waits (for room in a queue, for a stage to finish) while
// the counter stands still for the timeout gets an error naming each stage's state, instead of a
// hang.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace vkvio::odometry {

class Watchdog {
 public:
  enum class FrontendStage { WaitingForFrame, WaitingForPrediction, Tracking, HandingOver };
  enum class BackendStage { WaitingForInput, WaitingForImu, Estimating };

  /// 0 = never raise (the waits still wake now and then).
  explicit Watchdog(std::chrono::milliseconds timeout) : timeout_(timeout) {}

  void moved() { ++progress_; }
  void frontend_at(FrontendStage stage) { frontend_stage_.store(stage); }
  void frontend_frame(std::size_t frame_index) { frontend_frame_index_.store(frame_index); }
  void backend_at(BackendStage stage) { backend_stage_.store(stage); }
  void backend_frame(std::size_t frame_index, int64_t t_ns) {
    backend_frame_index_.store(frame_index);
    backend_frame_t_ns_.store(t_ns);
  }
  void backend_imu(int64_t t_ns) { backend_imu_t_ns_.store(t_ns); }

  /// Calls `try_wait(slice)` (true: done) until done; calls `stall()` (which must not return) when
  /// nothing moved for the timeout meanwhile.
  template <typename TryWait, typename Stall>
  void wait(TryWait&& try_wait, Stall&& stall) const {
    using std::chrono::milliseconds;
    const milliseconds slice = timeout_.count() > 0 ? std::min(timeout_, milliseconds(100)) : milliseconds(1000);
    uint64_t seen = progress_.load();
    auto unchanged_since = std::chrono::steady_clock::now();
    while (!try_wait(slice)) {
      const uint64_t progress = progress_.load();
      const auto now = std::chrono::steady_clock::now();
      if (progress != seen) {
        seen = progress;
        unchanged_since = now;
      } else if (timeout_.count() > 0 && now - unchanged_since >= timeout_) {
        stall();
      }
    }
  }

  /// The error message of a stall while the caller waits `what` ("for room in the frontend's
  /// queue"); `extra` ("; 2 frames in flight") is appended.
  [[nodiscard]] std::string stall_message(const char* what, const std::string& extra) const;

 private:
  std::chrono::milliseconds timeout_;
  std::atomic<uint64_t> progress_{0};
  std::atomic<FrontendStage> frontend_stage_{FrontendStage::WaitingForFrame};
  std::atomic<BackendStage> backend_stage_{BackendStage::WaitingForInput};
  std::atomic<std::size_t> frontend_frame_index_{0};
  std::atomic<std::size_t> backend_frame_index_{0};
  std::atomic<int64_t> backend_frame_t_ns_{0};
  std::atomic<int64_t> backend_imu_t_ns_{INT64_MIN};
};

}  // namespace vkvio::odometry
