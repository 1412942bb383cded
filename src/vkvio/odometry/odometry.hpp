// SPDX-License-Identifier: BSD-3-Clause
// The embeddable VIO pipeline: one frontend and one backend estimator, either on two threads with
// bounded queues between them (as Basalt) or synchronously on the caller's thread, where
// the output is the same bit for bit on every run. The class is a small front over parts with one
// job each (odometry_impl.hpp): the input gate, the IMU gaps, the frontend step, the backend step,
// the prediction mailbox and the watchdog.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/warning_sink.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/odometry/frame_health.hpp"

namespace vkvio::odometry {

struct OdometryConfig {
  backend::BackendConfig backend;
  /// Frontend output every n-th frame to the backend (optical_flow_skip_frames); ≥ 1.
  int skip_frames = 1;
  /// The backend hands the frontend IMU-predicted keypoint positions (optical_flow_predict_with_imu).
  bool predict_keypoints = true;
  /// Threaded: frame k+1's frontend waits for frame k's backend. What a frame's frontend takes from
  /// the backend is only the IMU-predicted keypoint positions and the depth guess; everything else
  /// (upload, pyramid, tracking, detection, matching) needs the frame and the frontend's own state.
  /// Waiting gives it the synchronous mode's prediction and depth guess (from frame k's state), and
  /// no frontend runs beside the backend. Not waiting (the default, as Basalt), frame k+1 gets the
  /// prediction of the backend's newest state when it starts (usually frame k-1's, carried to
  /// k+1 by the IMU), and its frontend runs while frame k's backend does.
  bool wait_for_prediction = false;
  /// Frontend and backend run on the caller's thread inside push_frame_set(): deterministic.
  bool synchronous = false;
  std::size_t frame_queue_capacity = 10;        ///< frames waiting for the frontend
  std::size_t observation_queue_capacity = 10;  ///< frontend results waiting for the backend
  std::size_t imu_queue_capacity = 300;         ///< IMU samples waiting for the backend
  /// Threaded: push_frame_set() first waits until fewer than this many frames are between push
  /// and result; 0 = no limit but the queue capacities. A producer faster than the pipeline (a
  /// recording played as fast as possible) otherwise fills every queue, and E2E then measures how
  /// long frames sat in them (≈ 20 frame times with the capacities above). 2 keeps the frontend
  /// and the backend busy at once with nothing queued in front of either.
  std::size_t max_frames_in_flight = 0;
  /// IMU samples further apart than this are reported (the gap is still integrated, as Basalt).
  int64_t imu_gap_warning_ns = 100'000'000;
  /// When a frame counts as degraded or lost, and when lost vision re-initialises the estimator.
  HealthConfig health;
  /// Where the IMU samples come from (e.g. the dataset's imu0/data.csv), named in IMU warnings.
  std::string imu_source;
  /// Threaded: a caller waiting in push_imu(), push_frame_set() or finish() while the pipeline
  /// makes no progress for this long gets a vkvio::Error naming the stage that stopped and what it
  /// waits for (a stage stuck in its work, an input that never comes); 0 = wait forever.
  std::chrono::milliseconds watchdog_timeout{60'000};
  /// Receives every warning (one line, no prefix); stderr "warning: ..." when empty. Called from
  /// the thread that found the problem.
  WarningSink on_warning;

  /// Takes skip_frames and predict_keypoints from a frontend config.
  static OdometryConfig from(const frontend::FrontendConfig& frontend_config,
                             const backend::BackendConfig& backend_config);
  /// Throws vkvio::Error naming the bad field.
  void validate() const;
};

enum class FrameStatus {
  Processed,     ///< frontend and backend ran; `pose` is set once the backend is initialised
  FrontendOnly,  ///< tracked but not handed to the backend (skip_frames)
  DroppedMissingImage,
  DroppedOutOfOrder,  ///< not after the previous frame
  DroppedNoImu,       ///< the IMU does not cover the frame's time (ends before it or starts after it)
  DroppedRealtime,    ///< backend fell behind with enforce_realtime on
  BackendFailed,      ///< the estimator threw; it was reset and starts again at the next frame
};
const char* frame_status_name(FrameStatus status);

/// One record per pushed frame, in frame order.
struct FrameResult {
  std::size_t frame_index = 0;
  int64_t t_ns = 0;
  FrameStatus status = FrameStatus::Processed;
  std::optional<backend::PoseEstimate> pose;
  FrontendStageTimes frontend_times;
  double backend_ms = 0;
  /// From the frame being available (push_frame_set()'s `available_at`, else the moment the frame
  /// entered the pipeline, after any max_frames_in_flight wait) to the result being ready; NaN-free,
  /// also for frames that only the frontend saw.
  double end_to_end_ms = 0;
  std::vector<std::size_t> tracked_points;  ///< per camera
  int num_landmarks = 0;
  bool is_keyframe = false;
  bool used_prediction = false;  ///< the frontend got IMU-predicted positions for this frame
  FrameHealth health = FrameHealth::Ok;
  std::string health_reason;  ///< why it is not ok (classify_frame)
  /// Trajectory segment: 0, then one more after each estimator reset (a failure or lost vision);
  /// poses of different segments are in different world frames.
  int segment = 0;
  /// With backend.report_landmarks: camera 0's keypoints of this frame (viewer, MCAP export).
  std::vector<Keypoint> cam0_keypoints;
};

enum class HealthState { NotInitialised, Tracking, Reinitialising };
struct Health {
  HealthState state = HealthState::NotInitialised;
  std::string reason;
};

class Odometry {
 public:
  using EstimatorFactory = std::function<std::unique_ptr<backend::VioEstimator>()>;

  /// `make_estimator` is called now and again after an estimator failure (a reset).
  Odometry(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend, EstimatorFactory make_estimator);
  /// The usual wiring: backend::make_vio_estimator(config.backend, calib).
  Odometry(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend, const camera::Calibration& calib);
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  /// Starts the two threads (nothing to start in synchronous mode). The first push calls it.
  void start();
  /// A raw IMU sample. Samples must come in time order and before the frames they cover; a
  /// non-finite or non-increasing sample is rejected with a warning naming its index and time.
  void push_imu(const ImuSample& sample);
  /// A frame. Waits while the frontend queue is full (threaded) or processes it (synchronous).
  /// A frame with a missing (empty) image or not after the previous frame is dropped with a warning.
  void push_frame_set(FrameSet frames);
  /// As above, with the time the frame became available (a live camera's delivery, a paced
  /// playback's release time): E2E counts from there, including any wait to enter the pipeline.
  void push_frame_set(FrameSet frames, std::chrono::steady_clock::time_point available_at);
  /// No more input: processes what is queued and joins the threads. Idempotent. Rethrows an
  /// error that stopped a thread (e.g. the frontend rejecting an image size).
  void finish();

  /// Results ready so far, in frame order (moved out).
  std::vector<FrameResult> take_results();
  [[nodiscard]] Health health() const;
  [[nodiscard]] std::size_t num_rejected_imu_samples() const;
  /// The frontend it runs, for its name() and device_name() (both safe while the pipeline runs).
  [[nodiscard]] const frontend::Frontend& frontend() const;

 private:
  class Impl;  // the parts (odometry_impl.hpp)
  std::unique_ptr<Impl> impl_;
};

/// The wiring every entry point shares (the vkvio app, the Python module, the examples, the
/// benchmarks): the frontend of `frontend_kind` on `device` (frontend::make_frontend) and VkVIO's
/// estimator for `calib` (backend::make_vio_estimator(config.backend, calib)). The backend's depth
/// guess reaches the frontend through Frontend::set_depth_guess_m; warnings go to config.on_warning.
/// Throws what make_frontend and the Odometry constructor throw.
[[nodiscard]] std::unique_ptr<Odometry> make_odometry(const OdometryConfig& config,
                                                      const frontend::FrontendConfig& frontend_config,
                                                      const camera::Calibration& calib,
                                                      std::string_view frontend_kind = "cpu",
                                                      const std::string& device = {});

}  // namespace vkvio::odometry
