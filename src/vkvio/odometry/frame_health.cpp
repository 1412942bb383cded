// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/frame_health.hpp"

#include <fmt/core.h>

#include <numeric>

#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {

const char* frame_health_name(FrameHealth health) {
  switch (health) {
    case FrameHealth::Ok: return "ok";
    case FrameHealth::Degraded: return "degraded";
    case FrameHealth::Lost: return "lost";
    case FrameHealth::NotInitialised: return "not_initialised";
    case FrameHealth::Dropped: return "dropped";
  }
  return "unknown";
}

FrameHealth classify_frame(const FrameResult& r, const HealthConfig& config, bool vision_started, std::string& reason) {
  reason.clear();
  switch (r.status) {
    case FrameStatus::DroppedMissingImage: reason = "missing image"; return FrameHealth::Dropped;
    case FrameStatus::DroppedOutOfOrder: reason = "out of order"; return FrameHealth::Dropped;
    case FrameStatus::DroppedNoImu: reason = "no IMU"; return FrameHealth::Dropped;
    case FrameStatus::DroppedRealtime: reason = "backend behind (realtime)"; return FrameHealth::Dropped;
    case FrameStatus::BackendFailed: reason = "estimator failed"; return FrameHealth::Lost;
    case FrameStatus::Processed:
    case FrameStatus::FrontendOnly: break;
  }
  const std::size_t points = std::accumulate(r.tracked_points.begin(), r.tracked_points.end(), std::size_t{0});
  if (r.status == FrameStatus::Processed && !r.pose) {
    reason = "estimator initialising";
    return FrameHealth::NotInitialised;
  }
  if (points == 0) {
    reason = vision_started ? "no tracked points" : "no tracked points yet";
    return vision_started ? FrameHealth::Lost : FrameHealth::NotInitialised;
  }
  if (r.status == FrameStatus::Processed && r.num_landmarks == 0) {
    reason = vision_started ? "no landmarks" : "no landmarks yet";
    return vision_started ? FrameHealth::Lost : FrameHealth::NotInitialised;
  }
  for (std::size_t cam = 0; cam < r.tracked_points.size(); ++cam) {
    if (r.tracked_points[cam] == 0) {
      reason = fmt::format("camera {} sees no points", cam);
      return FrameHealth::Degraded;
    }
  }
  if (r.status == FrameStatus::Processed && r.num_landmarks < config.min_landmarks) {
    reason = fmt::format("fewer than {} landmarks", config.min_landmarks);
    return FrameHealth::Degraded;
  }
  if (points < config.min_tracked_points) {
    reason = fmt::format("fewer than {} tracked points", config.min_tracked_points);
    return FrameHealth::Degraded;
  }
  return FrameHealth::Ok;
}

}  // namespace vkvio::odometry
