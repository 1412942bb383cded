// SPDX-License-Identifier: BSD-3-Clause
// Basalt's square-root sliding-window VIO behind a small interface.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

/// The newest state after a frame was processed.
struct PoseEstimate {
  int64_t t_ns = 0;
  SE3d T_world_imu;
  Eigen::Vector3d v_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_accel = Eigen::Vector3d::Zero();
  bool is_keyframe = false;
  int num_landmarks = 0;     ///< landmarks in the window
  int num_observations = 0;  ///< observations in the window
  /// Per camera: observations in the window made by it, and landmarks it hosts (a rig whose camera
  /// contributes nothing shows 0 there).
  std::vector<int> observations_per_camera;
  std::vector<int> landmarks_hosted_per_camera;
  int num_iterations = 0;  ///< optimiser iterations of this frame
  /// With BackendConfig::compute_covariance: the newest state's marginal covariance, tangent order
  /// position, rotation (world-frame), velocity, gyro bias, accel bias (backend/state_covariance.hpp).
  std::optional<Eigen::Matrix<double, 15, 15>> covariance;
  /// With BackendConfig::report_landmarks: the window's landmarks in the world frame (m).
  std::vector<Eigen::Vector3d> landmarks_world;
};

class VioEstimator {
 public:
  virtual ~VioEstimator() = default;
  /// Raw IMU sample (the static calibration is applied inside). Must come in time order;
  /// throws vkvio::Error on a non-monotonic or non-finite sample.
  virtual void add_imu(const ImuSample& raw) = 0;
  /// One frame of observations; IMU up to (and past) its time must already have been added.
  /// Returns the newest state, or nothing while the estimator is not initialised.
  virtual std::optional<PoseEstimate> add_frame(const FrameObservations& observations) = 0;
  /// For the frontend: per camera, the predicted pixel at `t_next_ns` of every landmark-backed id
  /// of `last` (IMU-predicted pose + landmark distance). Empty vectors when unknown.
  [[nodiscard]] virtual KeypointsPerCamera predict_keypoints(const FrameObservations& last,
                                                             int64_t t_next_ns) const = 0;
  /// Harmonic mean distance of the newest frame's landmarks (m), or the default when none.
  [[nodiscard]] virtual double average_depth_m() const = 0;
};

/// Float or double estimator according to config.use_double.
std::unique_ptr<VioEstimator> make_vio_estimator(const BackendConfig& config, const camera::Calibration& calib);

}  // namespace vkvio::backend
