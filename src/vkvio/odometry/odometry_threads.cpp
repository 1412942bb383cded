// SPDX-License-Identifier: BSD-3-Clause
// Odometry's threaded mode: the frontend and the backend thread, the prediction hand-off between
// them, and how the caller's waits end (finish, a failed thread, the watchdog).
#include <fmt/core.h>

#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/odometry/odometry_impl.hpp"

namespace vkvio::odometry {

void Odometry::Impl::start() {
  if (started_) return;
  started_ = true;
  if (config_.synchronous) return;
  frame_queue_ = std::make_unique<BoundedQueue<FrameWork>>(config_.frame_queue_capacity);
  inbox_ = std::make_unique<BackendInbox<FrameWork>>(config_.imu_queue_capacity, config_.observation_queue_capacity);
  backend_thread_ = std::thread([this] { backend_loop(); });
  frontend_thread_ = std::thread([this] { frontend_loop(); });
}

void Odometry::Impl::fail_thread(std::exception_ptr error) {
  signals_.keep_error(std::move(error));
  if (frame_queue_) frame_queue_->close();
  if (inbox_) inbox_->close();
  mailbox_.close();
  signals_.mark_failed();
}

bool Odometry::Impl::wait_for_room_in_flight() {
  bool failed = false;
  wait_watched("for room in the pipeline (max_frames_in_flight)", [&](std::chrono::milliseconds slice) {
    const std::optional<bool> entered = signals_.enter_flight_for(config_.max_frames_in_flight, slice);
    if (!entered) return false;
    failed = !*entered;
    return true;
  });
  return !failed;
}

void Odometry::Impl::raise_watchdog(const char* what) {
  const std::string in_flight =
      config_.max_frames_in_flight > 0 ? fmt::format("; {} frames in flight", signals_.in_flight()) : "";
  const Error error(watchdog_.stall_message(what, in_flight));
  fail_thread(std::make_exception_ptr(error));  // closes every queue: the threads return
  finished_ = true;
  join_threads();
  signals_.rethrow_error();  // the first error: this one unless a thread failed before
  throw error;               // not reached: an error was kept above
}

void Odometry::Impl::join_threads() {
  if (frontend_thread_.joinable()) frontend_thread_.join();
  if (backend_thread_.joinable()) backend_thread_.join();
}

void Odometry::Impl::frontend_loop() {
  try {
    while (auto work = frame_queue_->pop()) {
      watchdog_.frontend_frame(work->result.frame_index);
      watchdog_.frontend_at(Watchdog::FrontendStage::Tracking);
      const bool processed = work->result.status == FrameStatus::Processed;
      const bool wait = config_.wait_for_prediction && processed;
      // Waiting: the frames before this one are through the backend, whose state is then that of
      // the synchronous mode when it tracks this frame (its prediction and depth guess).
      if (wait) {
        watchdog_.frontend_at(Watchdog::FrontendStage::WaitingForPrediction);
        if (!mailbox_.wait_published(work->sequence)) break;
        watchdog_.frontend_at(Watchdog::FrontendStage::Tracking);
      }
      const std::optional<KeypointsPerCamera> prediction = mailbox_.take(
          work->result.t_ns, config_.predict_keypoints && processed,
          [this](int64_t t_ns) { return inbox_->request_prediction_if_idle(t_ns); }, wait);
      frontend_.run(*work, prediction ? &*prediction : nullptr, backend_.depth_guess_m());
      watchdog_.moved();
      watchdog_.frontend_at(Watchdog::FrontendStage::HandingOver);
      if (!inbox_->push_frame(std::move(*work))) break;
      watchdog_.moved();
      watchdog_.frontend_at(Watchdog::FrontendStage::WaitingForFrame);
    }
  } catch (...) {
    fail_thread(std::current_exception());
  }
  signals_.mark_done(Stage::Frontend);
}

void Odometry::Impl::backend_loop() {
  try {
    std::optional<FrameWork> pending;  // a frame waiting for the IMU to reach its time
    while (true) {
      watchdog_.backend_at(pending ? Watchdog::BackendStage::WaitingForImu : Watchdog::BackendStage::WaitingForInput);
      auto item = inbox_->pop(!pending.has_value());
      watchdog_.moved();
      if (!item) {
        if (!pending) break;
        run_backend(std::move(*pending));  // the input ended: the IMU will never reach it
        pending.reset();
        continue;
      }
      if (auto* sample = std::get_if<ImuSample>(&*item)) {
        backend_.feed(*sample);
      } else if (auto* coming = std::get_if<FrameComing>(&*item)) {
        backend_.announced(coming->t_ns);
      } else if (auto* request = std::get_if<PredictionRequest>(&*item)) {
        answer_prediction_request(request->t_ns);
      } else {
        pending.emplace(std::move(std::get<FrameWork>(*item)));
        watchdog_.backend_frame(pending->result.frame_index, pending->result.t_ns);
        if (config_.backend.enforce_realtime) {
          // Spec B.1: a backend that fell behind only processes the newest queued frame.
          std::deque<FrameWork> stale = inbox_->take_stale_frames();
          if (!stale.empty()) {
            stale.push_front(std::move(*pending));
            pending.reset();
            for (FrameWork& w : stale) {
              if (w.to_backend) w.result.status = FrameStatus::DroppedRealtime;
              w.to_backend = false;
              publish(std::move(w));
            }
            continue;
          }
        }
      }
      // Run it once the IMU reaches it, or once the producer's announcement of it has been taken
      // without the IMU reaching it: no more IMU will come for it, and the backend step drops it.
      if (pending && backend_.ready(*pending)) {
        run_backend(std::move(*pending));
        pending.reset();
      }
    }
  } catch (...) {
    fail_thread(std::current_exception());
  }
  signals_.mark_done(Stage::Backend);
}

void Odometry::Impl::post_prediction(const FrameObservations& latest) {
  const std::optional<int64_t> target_t_ns = mailbox_.next_target();
  if (!target_t_ns) return;  // the frontend has nothing queued to predict for
  if (gaps_.between(latest.t_ns, *target_t_ns)) return;
  // The IMU up to that frame is usually queued already (it is pushed before the frame).
  while (backend_.imu_t_ns() < *target_t_ns) {
    const auto sensor = inbox_->try_pop_sensor();
    if (!sensor) break;
    watchdog_.moved();
    if (const auto* sample = std::get_if<ImuSample>(&*sensor)) {
      backend_.feed(*sample);
    } else {
      backend_.announced(std::get<FrameComing>(*sensor).t_ns);
    }
  }
  mailbox_.post(*target_t_ns, backend_.predict(latest, *target_t_ns));
}

void Odometry::Impl::answer_prediction_request(int64_t t_ns) {
  mailbox_.answer(t_ns, backend_.predict_from_last(t_ns, gaps_));
}

void Odometry::Impl::finish() {
  if (finished_) return;
  finished_ = true;
  if (started_ && !config_.synchronous) {
    frame_queue_->close();
    wait_watched("for the frontend to finish the queued frames",
                 [&](std::chrono::milliseconds slice) { return signals_.wait_done_for(Stage::Frontend, slice); });
    inbox_->close();
    wait_watched("for the backend to finish the queued frames",
                 [&](std::chrono::milliseconds slice) { return signals_.wait_done_for(Stage::Backend, slice); });
    join_threads();
  }
  signals_.rethrow_error();
}

}  // namespace vkvio::odometry
