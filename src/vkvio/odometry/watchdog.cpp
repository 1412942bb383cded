// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/watchdog.hpp"

#include <fmt/core.h>

namespace vkvio::odometry {

std::string Watchdog::stall_message(const char* what, const std::string& extra) const {
  std::string frontend;
  switch (frontend_stage_.load()) {
    case FrontendStage::WaitingForFrame: frontend = "the frontend waits for a frame"; break;
    case FrontendStage::WaitingForPrediction:
      frontend = fmt::format("the frontend waits for the backend's state before frame #{} (wait_for_prediction)",
                             frontend_frame_index_.load());
      break;
    case FrontendStage::Tracking:
      frontend = fmt::format("the frontend is tracking frame #{}", frontend_frame_index_.load());
      break;
    case FrontendStage::HandingOver:
      frontend = fmt::format("the frontend waits for the backend to take frame #{}", frontend_frame_index_.load());
      break;
  }
  std::string backend;
  const int64_t imu_t_ns = backend_imu_t_ns_.load();
  const std::string last_imu = imu_t_ns == INT64_MIN ? std::string("none yet") : fmt::format("t_ns {}", imu_t_ns);
  switch (backend_stage_.load()) {
    case BackendStage::WaitingForInput:
      backend = fmt::format("the backend waits for input (last IMU {})", last_imu);
      break;
    case BackendStage::WaitingForImu:
      backend = fmt::format("the backend waits for IMU to reach t_ns {} of frame #{} (last IMU {})",
                            backend_frame_t_ns_.load(), backend_frame_index_.load(), last_imu);
      break;
    case BackendStage::Estimating:
      backend = fmt::format("the backend is running the estimator on frame #{} (t_ns {})", backend_frame_index_.load(),
                            backend_frame_t_ns_.load());
      break;
  }
  return fmt::format("pipeline watchdog: no progress for {:g} s while the caller waits {}: {}; {}{}",
                     static_cast<double>(timeout_.count()) * 1e-3, what, backend, frontend, extra);
}

}  // namespace vkvio::odometry
