// SPDX-License-Identifier: BSD-3-Clause
// OdometryConfig and the names of frame statuses.
#include "vkvio/odometry/odometry.hpp"

#include <fmt/core.h>

#include "vkvio/core/error.hpp"

namespace vkvio::odometry {

const char* frame_status_name(FrameStatus status) {
  switch (status) {
    case FrameStatus::Processed: return "processed";
    case FrameStatus::FrontendOnly: return "frontend_only";
    case FrameStatus::DroppedMissingImage: return "dropped_missing_image";
    case FrameStatus::DroppedOutOfOrder: return "dropped_out_of_order";
    case FrameStatus::DroppedNoImu: return "dropped_no_imu";
    case FrameStatus::DroppedRealtime: return "dropped_realtime";
    case FrameStatus::BackendFailed: return "backend_failed";
  }
  return "unknown";
}

OdometryConfig OdometryConfig::from(const frontend::FrontendConfig& frontend_config,
                                    const backend::BackendConfig& backend_config) {
  OdometryConfig config;
  config.backend = backend_config;
  config.skip_frames = frontend_config.skip_frames;
  config.predict_keypoints = frontend_config.predict_with_imu;
  return config;
}

void OdometryConfig::validate() const {
  const auto require = [](bool ok, const char* field, auto value, const char* expected) {
    if (!ok) throw make_error("odometry config: {} = {} is invalid (expected {})", field, value, expected);
  };
  require(skip_frames >= 1, "skip_frames", skip_frames, ">= 1");
  require(frame_queue_capacity >= 1, "frame_queue_capacity", frame_queue_capacity, ">= 1");
  require(observation_queue_capacity >= 1, "observation_queue_capacity", observation_queue_capacity, ">= 1");
  require(imu_queue_capacity >= 1, "imu_queue_capacity", imu_queue_capacity, ">= 1");
  require(imu_gap_warning_ns > 0, "imu_gap_warning_ns", imu_gap_warning_ns, "> 0");
  require(watchdog_timeout.count() >= 0, "watchdog_timeout (ms)", watchdog_timeout.count(), ">= 0 (0 = off)");
}

}  // namespace vkvio::odometry
