// SPDX-License-Identifier: BSD-3-Clause
// Odometry: the public front, and the parts' wiring on the caller's thread (the input gate, the
// synchronous mode, publishing results). The threads are in odometry_threads.cpp.
#include "vkvio/odometry/odometry.hpp"

#include <fmt/core.h>

#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/odometry/odometry_impl.hpp"

namespace vkvio::odometry {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

bool has_any(const KeypointsPerCamera& keypoints) {
  for (const auto& cam : keypoints) {
    if (!cam.empty()) return true;
  }
  return false;
}

OdometryConfig validated(OdometryConfig config) {
  config.validate();
  return config;
}

}  // namespace

Odometry::Impl::Impl(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend,
                     EstimatorFactory make_estimator)
    : config_(validated(std::move(config))),
      gate_(config_, gaps_),
      watchdog_(config_.watchdog_timeout),
      frontend_(std::move(frontend), config_.skip_frames, config_.on_warning, config_.backend.report_landmarks),
      backend_(config_, std::move(make_estimator), watchdog_) {}

void Odometry::Impl::push_imu(const ImuSample& sample) {
  VKVIO_ENSURE(!finished_, "push_imu after finish{}", "");
  start();
  if (!gate_.accept_imu(sample)) return;
  if (config_.synchronous) {
    backend_.feed(sample);
    return;
  }
  PushResult pushed = PushResult::TimedOut;
  wait_watched("to hand an IMU sample to the backend", [&](std::chrono::milliseconds slice) {
    pushed = inbox_->push_imu_for(sample, slice);
    return pushed != PushResult::TimedOut;
  });
  if (pushed != PushResult::Pushed) finish();  // a thread failed: rethrows its error
}

void Odometry::Impl::push_frame_set(FrameSet frames,
                                    std::optional<std::chrono::steady_clock::time_point> available_at) {
  VKVIO_ENSURE(!finished_, "push_frame_set after finish{}", "");
  start();
  FrameWork work;
  work.result.frame_index = frames.frame_index;
  work.result.t_ns = frames.t_ns;
  work.sequence = next_sequence_++;
  if (gate_.accept_frame(frames)) {
    work.frames = std::move(frames);
  } else {
    work.result.status = FrameStatus::DroppedOutOfOrder;
  }
  if (config_.synchronous) {
    work.pushed_at = available_at.value_or(std::chrono::steady_clock::now());
    run_synchronously(std::move(work));
    return;
  }
  // The IMU for this frame is in (the caller's contract): the backend may stop waiting for more.
  // Announced before the wait for room below, so that the backend, finishing the frame whose
  // result makes the room, already knows this frame and posts its prediction before it starts.
  if (work.result.status == FrameStatus::Processed) {
    PushResult announced = PushResult::TimedOut;
    wait_watched("to announce a frame to the backend", [&](std::chrono::milliseconds slice) {
      announced = inbox_->push_frame_coming_for(FrameComing{work.result.t_ns}, slice);
      return announced != PushResult::TimedOut;
    });
    if (announced != PushResult::Pushed) {
      finish();  // a thread failed: rethrows its error
      return;
    }
  }
  mailbox_.frame_queued(work.result.t_ns);
  if (config_.max_frames_in_flight > 0 && !wait_for_room_in_flight()) {
    finish();  // a thread failed: rethrows its error
    return;
  }
  work.pushed_at = available_at.value_or(std::chrono::steady_clock::now());
  bool pushed = false;
  wait_watched("for room in the frontend's queue", [&](std::chrono::milliseconds slice) {
    bool timed_out = false;
    pushed = frame_queue_->push_for(work, slice, timed_out);
    return !timed_out;
  });
  if (!pushed) finish();  // a thread failed: rethrows its error
}

void Odometry::Impl::run_synchronously(FrameWork&& work) {
  KeypointsPerCamera prediction;
  const std::optional<FrameObservations>& last = frontend_.last_output();
  const bool predict = config_.predict_keypoints && last.has_value() && work.result.status == FrameStatus::Processed &&
                       !gaps_.between(last->t_ns, work.result.t_ns);
  if (predict) prediction = backend_.predict(*last, work.result.t_ns);
  frontend_.run(work, predict && has_any(prediction) ? &prediction : nullptr, backend_.depth_guess_m());
  run_backend(std::move(work));
}

void Odometry::Impl::run_backend(FrameWork&& work) {
  backend_.run(work);
  if (!config_.synchronous && config_.predict_keypoints && work.to_backend &&
      work.result.status == FrameStatus::Processed) {
    post_prediction(work.observations);
  }
  publish(std::move(work));
}

void Odometry::Impl::publish(FrameWork&& work) {
  watchdog_.moved();
  work.result.end_to_end_ms = ms_since(work.pushed_at);
  backend_.finish_result(work.result);
  {
    std::lock_guard lock(results_mutex_);
    results_.push_back(std::move(work.result));
  }
  if (config_.synchronous) return;
  mailbox_.frame_published();
  if (config_.max_frames_in_flight > 0) signals_.leave_flight();
}

std::vector<FrameResult> Odometry::Impl::take_results() {
  std::lock_guard lock(results_mutex_);
  return std::exchange(results_, {});
}

Odometry::Odometry(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend, EstimatorFactory make_estimator)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(frontend), std::move(make_estimator))) {}

Odometry::~Odometry() {
  try {
    impl_->finish();
  } catch (const std::exception& e) {
    // A destructor must not throw; whoever wanted the error called finish() first.
    emit_warning(impl_->warnings(), fmt::format("odometry stopped with an error: {}", e.what()));
  }
}

void Odometry::start() { impl_->start(); }
void Odometry::push_imu(const ImuSample& sample) { impl_->push_imu(sample); }
void Odometry::push_frame_set(FrameSet frames) { impl_->push_frame_set(std::move(frames), std::nullopt); }
void Odometry::push_frame_set(FrameSet frames, std::chrono::steady_clock::time_point available_at) {
  impl_->push_frame_set(std::move(frames), available_at);
}
void Odometry::finish() { impl_->finish(); }
std::vector<FrameResult> Odometry::take_results() { return impl_->take_results(); }
Health Odometry::health() const { return impl_->health(); }
std::size_t Odometry::num_rejected_imu_samples() const { return impl_->num_rejected_imu_samples(); }
const frontend::Frontend& Odometry::frontend() const { return impl_->frontend(); }

}  // namespace vkvio::odometry
