// SPDX-License-Identifier: BSD-3-Clause
// Every backend parameter with Basalt's EuRoC defaults; the JSON reader accepts
// Basalt's `config.vio_*` names.
#pragma once

#include <cstdint>

namespace vkvio::backend {

struct BackendConfig {
  int max_states = 3;                    ///< vio_max_states
  int max_kfs = 7;                       ///< vio_max_kfs
  int min_frames_after_kf = 5;           ///< strict ">"
  double new_kf_keypoints_thresh = 0.7;  ///< connected ratio in cam0
  int max_iterations = 7;                ///< "≤"
  double obs_std_dev_px = 0.5;
  double obs_huber_thresh_px = 1.0;
  double min_triangulation_dist_m = 0.05;
  bool enforce_realtime = false;
  double lm_lambda_initial = 1e-4;
  double lm_lambda_min = 1e-6;
  double lm_lambda_max = 1e2;
  double init_pose_weight = 1e8;
  double init_ba_weight = 1e1;  ///< placed on indices 9-11 (a quirk of Basalt's)
  double init_bg_weight = 1e2;  ///< placed on indices 12-14
  bool marg_lost_landmarks = true;
  double kf_marg_feature_ratio = 0.1;
  bool triangulate_with_all_cams = true;  ///< host landmarks in every camera (Monado fork)
  bool use_double = false;                ///< float estimator by default, as Basalt
  double gravity_m_s2 = 9.81;
  double default_depth_m = 2.0;  ///< average_depth_m() without landmarks (optical_flow_matching_default_depth)
  /// An IMU gap: real samples further apart than this. A preintegration step inside one has no
  /// measurement (it holds the sample after the gap), so its noise is the platform's motion, below,
  /// not the sensor's: the IMU factor then bridges the gap loosely and vision carries the pose.
  /// Basalt has no such case (it keeps the sensor noise, and a held sample across 1 s of motion
  /// then pulls the trajectory off by decimetres).
  /// Config JSON (VkVIO's own keys): config.vio_imu_gap_ms, config.vio_imu_gap_accel_std (m/s²),
  /// config.vio_imu_gap_gyro_std (rad/s).
  int64_t imu_gap_ns = 50'000'000;
  double imu_gap_accel_std_m_s2 = 10.0;  ///< std of the unmeasured acceleration in a gap
  double imu_gap_gyro_std_rad_s = 3.0;   ///< std of the unmeasured rotation rate in a gap
  /// A preintegration step over (t_a, t_b] takes the two samples around its midpoint, linearly
  /// interpolated there, instead of Basalt's sample at t_b held over the whole step. A sample is
  /// the rate at its time stamp: holding it over the step before it integrates the motion half a
  /// sample period early (2.5 ms at 200 Hz), an error that grows with the jerk and that the
  /// estimator can only absorb in its biases (docs/accuracy.md: on fast machine-hall motion ATE
  /// −19 %, RTE −26 %, velocity error −30 %). Steps across an IMU gap hold the sample, as Basalt.
  /// Config JSON (VkVIO's own key): config.vio_imu_midpoint; false is Basalt's integration.
  bool imu_midpoint = true;
  /// A track whose landmark was marginalised is triangulated again without its observations that
  /// the prior already holds (backend/prior_observations.hpp); Basalt uses them again, counting
  /// those pixels twice. Config JSON (VkVIO's own key): config.vio_exclude_prior_observations.
  /// Off by default (Basalt's behaviour): it removes V201's drift step, but on the whole V1_01
  /// render it raised ATE from 0.0256 to 0.0343 m (docs/accuracy.md), so it is not yet a net gain.
  bool exclude_prior_observations = false;
  /// Estimates carry the newest state's covariance (one more linearisation per frame: off by default).
  bool compute_covariance = false;
  /// Estimates carry the window's landmarks in the world frame (and the odometry camera 0's
  /// keypoints in FrameResult): what a viewer or an export draws.
  bool report_landmarks = false;

  /// Throws vkvio::Error naming the bad field.
  void validate() const;
};

}  // namespace vkvio::backend
