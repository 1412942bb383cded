// SPDX-License-Identifier: BSD-3-Clause
// Feeding a recorded dataset to the pipeline either like a live sensor (each frame released at its
// sensor timestamp, optionally sped up) or as fast as possible, and what FE/BE/E2E then mean.
// Played as fast as possible into deep queues, a frame's E2E is mostly the time it waits behind
// the frames before it (≈ 630 ms on V1_01 with Basalt's capacities of 10), which no live system
// sees; so the as-fast-as-possible mode keeps only a few frames in the pipeline (Basalt's live
// case: the queues stay nearly empty) and realtime playback measures from the release time.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "vkvio/eval/run_files.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::pipeline {

struct PlaybackOptions {
  /// 0: as fast as possible. s > 0: frames are released at their sensor timestamps, played s
  /// times faster than recorded (1 = the recording's own rate).
  double realtime_speed = 0.0;
  /// As fast as possible and threaded: at most this many frames between push and result
  /// (odometry::OdometryConfig::max_frames_in_flight); 2 keeps frontend and backend busy at once.
  std::size_t max_frames_in_flight = 2;

  [[nodiscard]] bool realtime() const { return realtime_speed > 0.0; }
  /// Throws vkvio::Error naming the bad option.
  void validate() const;
};

/// Sets the pipeline up for the playback: the in-flight limit as fast as possible (threaded; 1 when
/// the frontend waits for the backend, wait_for_prediction); none in realtime, where a frame must
/// not wait for room, as a live camera does not. Set config.synchronous and wait_for_prediction first.
void configure_for_playback(odometry::OdometryConfig& config, const PlaybackOptions& playback);

/// Releases frames at their sensor timestamps (realtime) or at once.
class PlaybackClock {
 public:
  explicit PlaybackClock(double realtime_speed);
  /// Realtime: sleeps until the frame at sensor time `t_ns` is due (the first frame is due at
  /// once) and returns its due time, also when it is already late (the time it would have been
  /// delivered live). As fast as possible: returns now.
  std::chrono::steady_clock::time_point wait_until_due(int64_t t_ns);
  [[nodiscard]] bool realtime() const { return speed_ > 0.0; }
  /// Frames found more than 1 ms past their due time (the reader or the producer fell behind).
  [[nodiscard]] std::size_t late_frames() const { return late_frames_; }

 private:
  double speed_;
  std::optional<int64_t> first_t_ns_;
  std::chrono::steady_clock::time_point first_due_;
  std::size_t late_frames_ = 0;
};

/// {"mode", "realtime_speed", "max_frames_in_flight", "frontend", "backend", "e2e"}: the mode and
/// one-sentence definitions of FE, BE and E2E, for summary.json ("extra.timing_definition").
[[nodiscard]] nlohmann::json timing_definition(const odometry::OdometryConfig& config, const PlaybackOptions& playback);
/// "realtime x1", "as fast as possible, threaded, 2 frames in flight", "as fast as possible, synchronous".
[[nodiscard]] std::string playback_mode_name(const odometry::OdometryConfig& config, const PlaybackOptions& playback);

/// The --prediction-wait and --decode-threads help of `vkvio run` and `vkvio bench`.
[[nodiscard]] const char* prediction_wait_help();
[[nodiscard]] const char* decode_threads_help();

/// The console lines of a run: counts, FPS, FE/BE/E2E mean ± std and p99, then what E2E means here.
[[nodiscard]] std::string format_timing_summary(const std::string& dataset, std::size_t frames, std::size_t poses,
                                                const eval::RunTiming& timing, const odometry::OdometryConfig& config,
                                                const PlaybackOptions& playback);

}  // namespace vkvio::pipeline
