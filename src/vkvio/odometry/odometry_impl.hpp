// SPDX-License-Identifier: BSD-3-Clause
// Odometry's parts and how they are wired: the input gate and the IMU gaps on the caller's thread,
// then the frontend step and the backend step, either both on the caller's thread (synchronous)
// or each on its own thread with bounded queues between them, the prediction mailbox from the
// backend back to the frontend, and the watchdog over the waits. Private to odometry/.
#pragma once

#include <chrono>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "vkvio/odometry/backend_inbox.hpp"
#include "vkvio/odometry/backend_step.hpp"
#include "vkvio/odometry/bounded_queue.hpp"
#include "vkvio/odometry/frame_work.hpp"
#include "vkvio/odometry/frontend_step.hpp"
#include "vkvio/odometry/imu_gaps.hpp"
#include "vkvio/odometry/input_gate.hpp"
#include "vkvio/odometry/odometry.hpp"
#include "vkvio/odometry/prediction_mailbox.hpp"
#include "vkvio/odometry/stage_signals.hpp"
#include "vkvio/odometry/watchdog.hpp"

namespace vkvio::odometry {

class Odometry::Impl {
 public:
  Impl(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend, EstimatorFactory make_estimator);

  void start();
  void push_imu(const ImuSample& sample);
  void push_frame_set(FrameSet frames, std::optional<std::chrono::steady_clock::time_point> available_at);
  void finish();
  std::vector<FrameResult> take_results();
  [[nodiscard]] Health health() const { return backend_.health(); }
  [[nodiscard]] std::size_t num_rejected_imu_samples() const { return gate_.rejected_imu(); }
  [[nodiscard]] const frontend::Frontend& frontend() const { return frontend_.frontend(); }
  [[nodiscard]] const WarningSink& warnings() const { return config_.on_warning; }

 private:
  using Stage = StageSignals::Stage;

  /// Synchronous: the frontend, then the backend, on the caller's thread.
  void run_synchronously(FrameWork&& work);
  /// The backend step on one frame, then (threaded) the prediction for the next, then publish().
  void run_backend(FrameWork&& work);
  /// The frame's result joins the results (and leaves the frames in flight).
  void publish(FrameWork&& work);

  // Threaded (odometry_threads.cpp).
  void frontend_loop();
  void backend_loop();
  /// Backend thread: the prediction for the oldest frame the frontend has not started.
  void post_prediction(const FrameObservations& latest);
  /// Backend thread: the answer to the frontend's request for the frame at `t_ns`.
  void answer_prediction_request(int64_t t_ns);
  /// A thread stopped with `error`: closes every queue so that the others return.
  void fail_thread(std::exception_ptr error);
  /// Threaded with max_frames_in_flight: waits for room; false when a thread failed.
  bool wait_for_room_in_flight();
  /// Calls `try_wait(slice)` until done under the watchdog; `what` says what the caller waits for.
  template <typename TryWait>
  void wait_watched(const char* what, TryWait&& try_wait) {
    watchdog_.wait(try_wait, [&] { raise_watchdog(what); });
  }
  /// Stops the threads and throws the watchdog's error naming each stage's state.
  [[noreturn]] void raise_watchdog(const char* what);
  void join_threads();

  OdometryConfig config_;
  ImuGaps gaps_;
  InputGate gate_;
  Watchdog watchdog_;
  FrontendStep frontend_;
  BackendStep backend_;
  PredictionMailbox mailbox_;
  StageSignals signals_;

  std::unique_ptr<BoundedQueue<FrameWork>> frame_queue_;
  std::unique_ptr<BackendInbox<FrameWork>> inbox_;
  std::thread frontend_thread_;
  std::thread backend_thread_;
  std::size_t next_sequence_ = 0;  ///< caller's thread: frames pushed so far
  bool started_ = false;
  bool finished_ = false;

  mutable std::mutex results_mutex_;
  std::vector<FrameResult> results_;
};

}  // namespace vkvio::odometry
