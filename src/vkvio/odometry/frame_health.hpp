// SPDX-License-Identifier: BSD-3-Clause
// How much vision contributed to each frame's pose: ok, degraded (few landmarks or points, or a
// camera that sees nothing), lost (no visual constraint: the pose is IMU-only prediction), not
// initialised, dropped. A user of the trajectory needs to know which poses vision stood behind.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace vkvio::odometry {

struct FrameResult;

enum class FrameHealth {
  Ok,
  Degraded,        ///< vision contributed, but little (see HealthConfig)
  Lost,            ///< no visual constraint on this frame: its pose is the IMU's prediction
  NotInitialised,  ///< the estimator has no pose yet (the first frame, or after a reset)
  Dropped,         ///< the frame never reached the estimator (missing image, no IMU, ...)
};
/// "ok", "degraded", "lost", "not_initialised", "dropped" (frames.csv's `state` column).
const char* frame_health_name(FrameHealth health);

struct HealthConfig {
  int min_landmarks = 15;               ///< fewer landmarks in the window: degraded
  std::size_t min_tracked_points = 20;  ///< fewer frontend points (all cameras): degraded
  /// Vision lost this long (sensor time): the estimator is re-initialised and a new trajectory
  /// segment starts, as after an estimator failure. 0 = never.
  int64_t reinit_after_lost_ns = 1'000'000'000;
};

/// The frame's health and, unless ok, why (a short phrase without per-frame numbers, so that
/// reasons can be counted: "fewer than 15 landmarks", "camera 1 sees no points").
/// `vision_started`: a frame since the estimator's (re)initialisation had vision (ok or degraded).
/// Until then a frame without landmarks or points is not initialised rather than lost: a rig
/// without stereo overlap has no landmark before it has moved.
[[nodiscard]] FrameHealth classify_frame(const FrameResult& result, const HealthConfig& config, bool vision_started,
                                         std::string& reason);

}  // namespace vkvio::odometry
