// SPDX-License-Identifier: BSD-3-Clause
// The embeddable VIO pipeline: one frontend and one backend estimator, either on two threads with
// bounded queues between them (as Basalt, spec B.1) or synchronously on the caller's thread, where
// the output is the same bit for bit on every run.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <exception>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/odometry/backend_inbox.hpp"
#include "vkvio/odometry/bounded_queue.hpp"

namespace vkvio::odometry {

struct OdometryConfig {
  backend::BackendConfig backend;
  /// Frontend output every n-th frame to the backend (optical_flow_skip_frames); ≥ 1.
  int skip_frames = 1;
  /// The backend hands the frontend IMU-predicted keypoint positions (optical_flow_predict_with_imu).
  bool predict_keypoints = true;
  /// Frontend and backend run on the caller's thread inside push_frame_set(): deterministic.
  bool synchronous = false;
  std::size_t frame_queue_capacity = 10;        ///< frames waiting for the frontend
  std::size_t observation_queue_capacity = 10;  ///< frontend results waiting for the backend
  std::size_t imu_queue_capacity = 300;         ///< IMU samples waiting for the backend
  /// IMU samples further apart than this are reported (the gap is still integrated, as Basalt).
  int64_t imu_gap_warning_ns = 100'000'000;
  /// Receives every warning (one line, no prefix); stderr "warning: ..." when empty. Called from
  /// the thread that found the problem.
  std::function<void(const std::string&)> on_warning;

  /// Takes skip_frames and predict_keypoints from a frontend config.
  static OdometryConfig from(const frontend::FrontendConfig& frontend_config,
                             const backend::BackendConfig& backend_config);
  /// Throws vkvio::Error naming the bad field.
  void validate() const;
};

enum class FrameStatus {
  Processed,         ///< frontend and backend ran; `pose` is set once the backend is initialised
  FrontendOnly,      ///< tracked but not handed to the backend (skip_frames)
  DroppedMissingImage,
  DroppedOutOfOrder, ///< not after the previous frame
  DroppedNoImu,      ///< the IMU does not reach the frame's time
  DroppedRealtime,   ///< backend fell behind with enforce_realtime on
  BackendFailed,     ///< the estimator threw; it was reset and starts again at the next frame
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
  double end_to_end_ms = 0;         ///< push_frame_set() entry to the result being ready
  std::vector<std::size_t> tracked_points;  ///< per camera
  int num_landmarks = 0;
  bool is_keyframe = false;
  bool used_prediction = false;     ///< the frontend got IMU-predicted positions for this frame
};

enum class HealthState { NotInitialised, Tracking, Reinitialising };
struct Health {
  HealthState state = HealthState::NotInitialised;
  std::string reason;
};

namespace detail {
/// A frame on its way through the pipeline, with what its result needs.
struct FrameWork {
  FrameSet frames;                              ///< emptied once the frontend has run
  FrameObservations observations;
  FrameResult result;
  std::chrono::steady_clock::time_point pushed_at;
  bool to_backend = false;                      ///< false: dropped or skipped, only published
};
}  // namespace detail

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
  /// No more input: processes what is queued and joins the threads. Idempotent. Rethrows an
  /// error that stopped a thread (e.g. the frontend rejecting an image size).
  void finish();

  /// Results ready so far, in frame order (moved out).
  std::vector<FrameResult> take_results();
  [[nodiscard]] Health health() const;
  [[nodiscard]] std::size_t num_rejected_imu_samples() const { return rejected_imu_; }

 private:
  using Work = detail::FrameWork;

  void warn(const std::string& message) const;
  void frontend_loop();
  void backend_loop();
  /// Checks the frame, runs the frontend on it (with `prediction` if not null).
  void run_frontend(Work& work, const KeypointsPerCamera* prediction);
  /// Runs the estimator on one frontend output whose IMU it already holds (or can never get:
  /// then the frame is dropped) and publishes the result.
  void run_backend(Work&& work);
  void feed_estimator(const ImuSample& sample);
  /// Threaded: prediction for the next frame the frontend will start.
  void publish_prediction(const FrameObservations& latest);
  void publish(Work&& work);
  void fail_thread(std::exception_ptr error);

  OdometryConfig config_;
  std::unique_ptr<frontend::Frontend> frontend_;
  EstimatorFactory make_estimator_;
  std::unique_ptr<backend::VioEstimator> estimator_;

  // Input checks, on the caller's thread.
  std::size_t imu_count_ = 0;
  int64_t last_pushed_imu_t_ns_ = INT64_MIN;
  int64_t last_pushed_frame_t_ns_ = INT64_MIN;
  std::atomic<std::size_t> rejected_imu_{0};

  // Frontend side.
  std::size_t frontend_frames_ = 0;            ///< frames the frontend has tracked
  std::optional<FrameObservations> last_frontend_output_;

  // Backend side: the IMU the estimator holds, kept since the last processed frame so that a
  // reset estimator can be fed again.
  int64_t estimator_imu_t_ns_ = INT64_MIN;
  std::deque<ImuSample> imu_since_last_frame_;
  std::optional<FrameObservations> last_backend_observations_;

  // Threads and queues.
  std::unique_ptr<BoundedQueue<Work>> frame_queue_;
  std::unique_ptr<BackendInbox<Work>> inbox_;
  std::thread frontend_thread_;
  std::thread backend_thread_;
  bool started_ = false;
  bool finished_ = false;
  std::mutex error_mutex_;
  std::exception_ptr thread_error_;

  // Backend → frontend prediction (threaded) and the times of frames the frontend has not started.
  std::mutex prediction_mutex_;
  int64_t prediction_target_t_ns_ = -1;
  KeypointsPerCamera prediction_;
  std::deque<int64_t> queued_frame_times_ns_;

  mutable std::mutex results_mutex_;
  std::vector<FrameResult> results_;
  Health health_;
};

}  // namespace vkvio::odometry
