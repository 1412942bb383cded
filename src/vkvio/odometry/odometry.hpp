// SPDX-License-Identifier: BSD-3-Clause
// The embeddable VIO pipeline: one frontend and one backend estimator, either on two threads with
// bounded queues between them (as Basalt, spec B.1) or synchronously on the caller's thread, where
// the output is the same bit for bit on every run.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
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
#include "vkvio/odometry/frame_health.hpp"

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
  /// Hands the backend's average landmark depth (VioEstimator::average_depth_m(), spec E.1 item 3)
  /// to the frontend before each frame: the depth of reprojection matching guesses and of the
  /// non-overlap masks. The Frontend interface has no such call, so the caller supplies it (e.g. a
  /// cast to its concrete frontend); empty = not used.
  std::function<void(frontend::Frontend&, double)> apply_depth_guess;
  /// Threaded: a caller waiting in push_imu(), push_frame_set() or finish() while the pipeline
  /// makes no progress for this long gets a vkvio::Error naming the stage that stopped and what it
  /// waits for (a stage stuck in its work, an input that never comes); 0 = wait forever.
  std::chrono::milliseconds watchdog_timeout{60'000};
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
  DroppedNoImu,      ///< the IMU does not cover the frame's time (ends before it or starts after it)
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
  /// From the frame being available (push_frame_set()'s `available_at`, else the moment the frame
  /// entered the pipeline, after any max_frames_in_flight wait) to the result being ready; NaN-free,
  /// also for frames that only the frontend saw.
  double end_to_end_ms = 0;
  std::vector<std::size_t> tracked_points;  ///< per camera
  int num_landmarks = 0;
  bool is_keyframe = false;
  bool used_prediction = false;     ///< the frontend got IMU-predicted positions for this frame
  FrameHealth health = FrameHealth::Ok;
  std::string health_reason;        ///< why it is not ok (classify_frame)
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
  /// As above, with the time the frame became available (a live camera's delivery, a paced
  /// playback's release time): E2E counts from there, including any wait to enter the pipeline.
  void push_frame_set(FrameSet frames, std::chrono::steady_clock::time_point available_at);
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
  /// A new estimator, fed the IMU kept since the last frame; the next pose starts a new segment.
  void reset_estimator(const std::string& why);
  /// Backend: sets the frame's health, counts how long vision has been lost and resets the
  /// estimator once it is too long.
  void watch_vision(FrameResult& result);
  /// Threaded: prediction for the next frame the frontend will start.
  void publish_prediction(const FrameObservations& latest);
  /// Threaded, backend thread: answers the frontend's request for the frame at `t_ns` (an empty
  /// prediction when there is none to make).
  void answer_prediction_request(int64_t t_ns);
  /// Threaded, frontend thread: the prediction the backend published for `t_ns`, asking an idle
  /// backend for one when none is there (realtime playback: nothing is queued ahead to predict for).
  /// Also takes the frame off the queued times; `wanted` false: only that (a dropped frame).
  std::optional<KeypointsPerCamera> take_prediction(int64_t t_ns, bool wanted);
  void publish(Work&& work);
  void fail_thread(std::exception_ptr error);
  void push_frame_set(FrameSet frames, std::optional<std::chrono::steady_clock::time_point> available_at);
  /// Threaded with max_frames_in_flight: waits for room; false when a thread failed.
  bool wait_for_room_in_flight();
  /// Calls `try_wait(slice)` (true: done) until done, raising the watchdog's error when the
  /// pipeline makes no progress for config_.watchdog_timeout meanwhile. `what` says what the
  /// caller waits for.
  template <typename TryWait>
  void wait_watched(const char* what, TryWait&& try_wait);
  /// Stops the threads and throws the watchdog's error naming each stage's state.
  [[noreturn]] void raise_watchdog(const char* what);
  /// Joins both threads (they are told to stop first by closing their inputs).
  void join_threads();
  void mark_done(bool& done_flag);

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
  int64_t first_imu_t_ns_ = INT64_MIN;
  /// Newest frame the producer announced (FrameComing): every sample it will push before that
  /// frame has been taken, so a frame up to this time that the IMU does not reach never will be.
  int64_t imu_announced_t_ns_ = INT64_MIN;
  std::deque<ImuSample> imu_since_last_frame_;
  std::optional<FrameObservations> last_backend_observations_;
  std::size_t frames_without_imu_ = 0;   ///< dropped as DroppedNoImu so far
  int64_t lost_since_t_ns_ = INT64_MIN;  ///< first frame of the current run of lost frames
  bool vision_started_ = false;           ///< a frame since the last (re)initialisation had vision
  int segment_ = 0;

  // Threads and queues.
  std::unique_ptr<BoundedQueue<Work>> frame_queue_;
  std::unique_ptr<BackendInbox<Work>> inbox_;
  std::thread frontend_thread_;
  std::thread backend_thread_;
  bool started_ = false;
  std::mutex flight_mutex_;
  std::condition_variable flight_cv_;
  std::size_t frames_in_flight_ = 0;  ///< pushed (threaded), result not published yet
  bool threads_failed_ = false;       ///< under flight_mutex_: wakes a producer waiting for room
  bool frontend_done_ = false;        ///< under flight_mutex_: the frontend thread has returned
  bool backend_done_ = false;         ///< under flight_mutex_

  // What the watchdog reports: a counter every stage bumps when it moves, and each stage's state.
  enum class FrontendStage { WaitingForFrame, Tracking, HandingOver };
  enum class BackendStage { WaitingForInput, WaitingForImu, Estimating };
  std::atomic<uint64_t> progress_{0};
  std::atomic<FrontendStage> frontend_stage_{FrontendStage::WaitingForFrame};
  std::atomic<BackendStage> backend_stage_{BackendStage::WaitingForInput};
  std::atomic<std::size_t> frontend_frame_index_{0};
  std::atomic<std::size_t> backend_frame_index_{0};
  std::atomic<int64_t> backend_frame_t_ns_{0};
  std::atomic<int64_t> backend_imu_t_ns_{INT64_MIN};
  bool finished_ = false;
  std::mutex error_mutex_;
  std::exception_ptr thread_error_;

  // Backend → frontend prediction (threaded) and the times of frames the frontend has not started.
  std::mutex prediction_mutex_;
  int64_t prediction_target_t_ns_ = -1;
  KeypointsPerCamera prediction_;
  std::condition_variable prediction_cv_;
  int64_t prediction_answered_t_ns_ = -1;  ///< newest request the backend answered
  std::deque<int64_t> queued_frame_times_ns_;
  std::atomic<double> depth_guess_m_{0.0};  ///< 0 = none yet
  /// IMU gaps seen (last sample before, first after), newest last: no predictions across them.
  std::deque<std::pair<int64_t, int64_t>> imu_gaps_ns_;
  [[nodiscard]] bool gap_between(int64_t from_t_ns, int64_t to_t_ns);

  mutable std::mutex results_mutex_;
  std::vector<FrameResult> results_;
  Health health_;
};

}  // namespace vkvio::odometry
