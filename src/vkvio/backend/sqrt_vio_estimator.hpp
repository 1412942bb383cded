// SPDX-License-Identifier: BSD-3-Clause
// Basalt's SqrtKeypointVioEstimator: per frame, IMU prediction, landmark
// bookkeeping, keyframe decision and triangulation, then LM optimisation and marginalisation.
#pragma once

#include <deque>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "vkvio/backend/prior_observations.hpp"
#include "vkvio/backend/sliding_window.hpp"
#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/backend/window_marginalizer.hpp"
#include "vkvio/backend/window_optimizer.hpp"

namespace vkvio::backend {

/// Wall time of one add_frame's phases (ms), for profiling (bench/backend_replay).
struct FramePhaseTimes {
  double prepare_ms = 0;      ///< IMU preintegration, connecting observations, keyframe decision
  double triangulate_ms = 0;  ///< new landmarks of a keyframe
  OptimizeStats optimize;     ///< LM, with its own phases
  double marginalize_linearize_ms = 0;
  double marginalize_stack_ms = 0;
  double marginalize_qr_ms = 0;  ///< waiting for a marginalisation QR: the previous frame's, before this one's
                                 ///< optimisation (this frame's own at its end with compute_covariance)
  double marginalize_update_ms = 0;
  double finish_ms = 0;                ///< average depth and the estimate
  int marginalized_landmarks = 0;      ///< landmarks whose blocks went into the new prior
  bool marginalized_keyframe = false;  ///< a keyframe pose left the window
};

template <typename Scalar>
class SqrtVioEstimator final : public VioEstimator {
 public:
  SqrtVioEstimator(const BackendConfig& config, const camera::Calibration& calib);

  void add_imu(const ImuSample& raw) override;
  std::optional<PoseEstimate> add_frame(const FrameObservations& observations) override;
  [[nodiscard]] KeypointsPerCamera predict_keypoints(const FrameObservations& last, int64_t t_next_ns) const override;
  [[nodiscard]] double average_depth_m() const override { return average_depth_m_; }

  /// Read-only view for tests and benchmarks. Its prior is a frame behind after a marginalisation
  /// (without compute_covariance): the QR runs on past add_frame(), and the next add_frame()
  /// installs the new prior before it optimises.
  [[nodiscard]] const SlidingWindow<Scalar>& window() const { return window_; }
  [[nodiscard]] const OptimizeStats& last_optimize_stats() const { return last_stats_; }
  [[nodiscard]] const FramePhaseTimes& last_phase_times() const { return last_times_; }
  [[nodiscard]] const PriorObservations& prior_observations() const { return prior_observations_; }

 private:
  /// Preintegration over (t0, t1] from the buffered samples, or nothing when no sample is there.
  [[nodiscard]] std::optional<ImuPreintegration> integrate_imu(int64_t t0_ns, int64_t t1_ns,
                                                               const Eigen::Vector3d& bias_gyro,
                                                               const Eigen::Vector3d& bias_accel) const;
  bool initialize(int64_t t_ns);
  void triangulate_new_landmarks(const FrameObservations& frame, int cam, int* created);
  [[nodiscard]] PoseEstimate make_estimate(bool is_keyframe) const;
  /// The pending marginalisation's prior into the window, and its JᵀJ into the optimiser's workspace.
  void install_pending_prior(double* wait_ms, double* update_ms);

  BackendConfig config_;
  camera::Calibration calib_;
  Eigen::Vector3d accel_var_d_;
  Eigen::Vector3d gyro_var_d_;

  std::deque<ImuSample> imu_;  ///< statically calibrated samples newer than the newest state
  int64_t last_imu_t_ns_ = INT64_MIN;
  /// Newest sample dropped from imu_ (at or before the newest state); t_ns INT64_MIN before any.
  ImuSample consumed_imu_{.t_ns = INT64_MIN};
  void drop_imu_up_to(int64_t t_ns);

  SlidingWindow<Scalar> window_;
  std::map<int64_t, FrameObservations> frames_;  ///< frontend results of the window's frames
  std::map<int64_t, int> num_points_kf_;
  std::map<int64_t, int> num_points_connected_;
  PriorObservations prior_observations_;  ///< kept always; used with config.exclude_prior_observations
  int frames_after_kf_ = 0;
  bool initialized_ = false;
  bool opt_started_ = false;
  double average_depth_m_;
  OptimizeStats last_stats_;
  FramePhaseTimes last_times_;
  OptimizerWorkspace<Scalar> optimizer_workspace_;
  PendingPrior<Scalar> pending_prior_;  ///< a marginalisation's QR, running until the next add_frame()
};

}  // namespace vkvio::backend
