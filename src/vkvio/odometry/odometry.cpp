// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/odometry.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::odometry {

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

/// " in <file>" when the IMU source is known.
std::string source_suffix(const std::string& source) { return source.empty() ? std::string() : " in " + source; }

bool has_any(const KeypointsPerCamera& keypoints) {
  for (const auto& cam : keypoints) {
    if (!cam.empty()) return true;
  }
  return false;
}

}  // namespace

Odometry::Odometry(OdometryConfig config, std::unique_ptr<frontend::Frontend> frontend, EstimatorFactory make_estimator)
    : config_(std::move(config)), frontend_(std::move(frontend)), make_estimator_(std::move(make_estimator)) {
  config_.validate();
  VKVIO_ENSURE(frontend_ != nullptr, "odometry needs a frontend{}", "");
  VKVIO_ENSURE(static_cast<bool>(make_estimator_), "odometry needs an estimator factory{}", "");
  estimator_ = make_estimator_();
  VKVIO_ENSURE(estimator_ != nullptr, "the estimator factory returned nothing{}", "");
  health_.reason = "waiting for the first frame";
}

Odometry::~Odometry() {
  try {
    finish();
  } catch (const std::exception& e) {
    // A destructor must not throw; whoever wanted the error called finish() first.
    warn(fmt::format("odometry stopped with an error: {}", e.what()));
  }
}

void Odometry::warn(const std::string& message) const {
  if (config_.on_warning) {
    config_.on_warning(message);
  } else {
    fmt::print(stderr, "warning: {}\n", message);
  }
}

void Odometry::start() {
  if (started_) return;
  started_ = true;
  if (config_.synchronous) return;
  frame_queue_ = std::make_unique<BoundedQueue<Work>>(config_.frame_queue_capacity);
  inbox_ = std::make_unique<BackendInbox<Work>>(config_.imu_queue_capacity, config_.observation_queue_capacity);
  backend_thread_ = std::thread([this] { backend_loop(); });
  frontend_thread_ = std::thread([this] { frontend_loop(); });
}

void Odometry::fail_thread(std::exception_ptr error) {
  {
    std::lock_guard lock(error_mutex_);
    if (!thread_error_) thread_error_ = std::move(error);
  }
  if (frame_queue_) frame_queue_->close();
  if (inbox_) inbox_->close();
  {
    std::lock_guard lock(flight_mutex_);
    threads_failed_ = true;
  }
  flight_cv_.notify_all();
}

template <typename TryWait>
void Odometry::wait_watched(const char* what, TryWait&& try_wait) {
  using std::chrono::milliseconds;
  const milliseconds timeout = config_.watchdog_timeout;
  const milliseconds slice = timeout.count() > 0 ? std::min(timeout, milliseconds(100)) : milliseconds(1000);
  uint64_t seen = progress_.load();
  auto unchanged_since = std::chrono::steady_clock::now();
  while (!try_wait(slice)) {
    const uint64_t progress = progress_.load();
    const auto now = std::chrono::steady_clock::now();
    if (progress != seen) {
      seen = progress;
      unchanged_since = now;
    } else if (timeout.count() > 0 && now - unchanged_since >= timeout) {
      raise_watchdog(what);
    }
  }
}

void Odometry::join_threads() {
  if (frontend_thread_.joinable()) frontend_thread_.join();
  if (backend_thread_.joinable()) backend_thread_.join();
}

void Odometry::mark_done(bool& done_flag) {
  {
    std::lock_guard lock(flight_mutex_);
    done_flag = true;
  }
  flight_cv_.notify_all();
}

bool Odometry::wait_for_room_in_flight() {
  bool failed = false;
  wait_watched("for room in the pipeline (max_frames_in_flight)", [&](std::chrono::milliseconds slice) {
    std::unique_lock lock(flight_mutex_);
    if (!flight_cv_.wait_for(lock, slice,
                             [&] { return threads_failed_ || frames_in_flight_ < config_.max_frames_in_flight; })) {
      return false;
    }
    failed = threads_failed_;
    if (!failed) ++frames_in_flight_;
    return true;
  });
  return !failed;
}

void Odometry::push_imu(const ImuSample& sample) {
  VKVIO_ENSURE(!finished_, "push_imu after finish{}", "");
  start();
  const std::size_t index = imu_count_++;
  if (!sample.gyro_rad_s.allFinite() || !sample.accel_m_s2.allFinite()) {
    ++rejected_imu_;
    warn(fmt::format("IMU sample #{}{} (t_ns {}) is not finite (gyro {} {} {}, accel {} {} {}): rejected", index,
                     source_suffix(config_.imu_source), sample.t_ns, sample.gyro_rad_s.x(), sample.gyro_rad_s.y(), sample.gyro_rad_s.z(),
                     sample.accel_m_s2.x(), sample.accel_m_s2.y(), sample.accel_m_s2.z()));
    return;
  }
  if (last_pushed_imu_t_ns_ != INT64_MIN && sample.t_ns <= last_pushed_imu_t_ns_) {
    ++rejected_imu_;
    warn(fmt::format("IMU sample #{}{} (t_ns {}) is not after the previous sample (t_ns {}): rejected", index,
                     source_suffix(config_.imu_source), sample.t_ns, last_pushed_imu_t_ns_));
    return;
  }
  if (last_pushed_imu_t_ns_ != INT64_MIN && sample.t_ns - last_pushed_imu_t_ns_ > config_.imu_gap_warning_ns) {
    warn(fmt::format("IMU gap of {:.3f} s{}: no samples from t_ns {} to {} (before sample #{}): integrated across it, "
                     "no IMU-predicted keypoints across it",
                     ns_to_s(sample.t_ns - last_pushed_imu_t_ns_), source_suffix(config_.imu_source),
                     last_pushed_imu_t_ns_, sample.t_ns, index));
    std::lock_guard lock(prediction_mutex_);
    imu_gaps_ns_.emplace_back(last_pushed_imu_t_ns_, sample.t_ns);
    if (imu_gaps_ns_.size() > 16) imu_gaps_ns_.pop_front();
  }
  last_pushed_imu_t_ns_ = sample.t_ns;
  if (config_.synchronous) {
    feed_estimator(sample);
    return;
  }
  PushResult pushed = PushResult::TimedOut;
  wait_watched("to hand an IMU sample to the backend", [&](std::chrono::milliseconds slice) {
    pushed = inbox_->push_imu_for(sample, slice);
    return pushed != PushResult::TimedOut;
  });
  if (pushed != PushResult::Pushed) finish();  // a thread failed: rethrows its error
}

void Odometry::push_frame_set(FrameSet frames) { push_frame_set(std::move(frames), std::nullopt); }

void Odometry::push_frame_set(FrameSet frames, std::chrono::steady_clock::time_point available_at) {
  push_frame_set(std::move(frames), std::optional(available_at));
}

void Odometry::push_frame_set(FrameSet frames, std::optional<std::chrono::steady_clock::time_point> available_at) {
  VKVIO_ENSURE(!finished_, "push_frame_set after finish{}", "");
  start();
  const bool limited = !config_.synchronous && config_.max_frames_in_flight > 0;
  if (limited && !wait_for_room_in_flight()) {
    finish();  // a thread failed: rethrows its error
    return;
  }
  Work work;
  work.pushed_at = available_at.value_or(std::chrono::steady_clock::now());
  work.result.frame_index = frames.frame_index;
  work.result.t_ns = frames.t_ns;
  if (last_pushed_frame_t_ns_ != INT64_MIN && frames.t_ns <= last_pushed_frame_t_ns_) {
    warn(fmt::format("frame #{} (t_ns {}) is not after the previous frame (t_ns {}): dropped", frames.frame_index,
                     frames.t_ns, last_pushed_frame_t_ns_));
    work.result.status = FrameStatus::DroppedOutOfOrder;
  } else {
    last_pushed_frame_t_ns_ = frames.t_ns;
    work.frames = std::move(frames);
  }

  if (config_.synchronous) {
    KeypointsPerCamera prediction;
    const bool predict = config_.predict_keypoints && last_frontend_output_.has_value() &&
                         work.result.status == FrameStatus::Processed &&
                         !gap_between(last_frontend_output_->t_ns, work.result.t_ns);
    if (predict) prediction = estimator_->predict_keypoints(*last_frontend_output_, work.result.t_ns);
    run_frontend(work, predict && has_any(prediction) ? &prediction : nullptr);
    run_backend(std::move(work));
    return;
  }
  // The IMU for this frame is in (the caller's contract): the backend may stop waiting for more.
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
  {
    std::lock_guard lock(prediction_mutex_);
    queued_frame_times_ns_.push_back(work.result.t_ns);
  }
  bool pushed = false;
  wait_watched("for room in the frontend's queue", [&](std::chrono::milliseconds slice) {
    bool timed_out = false;
    pushed = frame_queue_->push_for(work, slice, timed_out);
    return !timed_out;
  });
  if (!pushed) finish();  // a thread failed: rethrows its error
}

void Odometry::run_frontend(Work& work, const KeypointsPerCamera* prediction) {
  if (work.result.status != FrameStatus::Processed) return;
  if (config_.apply_depth_guess) {
    const double depth_m = depth_guess_m_.load();
    if (depth_m > 0) config_.apply_depth_guess(*frontend_, depth_m);
  }
  FrameSet frames = std::move(work.frames);
  work.frames = FrameSet{};
  bool missing = frames.images.empty();
  for (std::size_t cam = 0; cam < frames.images.size() && !missing; ++cam) {
    if (frames.images[cam].empty()) {
      missing = true;
      warn(fmt::format("frame #{} (t_ns {}): camera {} has no image: frame dropped, the IMU carries on",
                       frames.frame_index, frames.t_ns, cam));
    }
  }
  if (missing) {
    if (frames.images.empty()) {
      warn(fmt::format("frame #{} (t_ns {}) has no images: frame dropped", frames.frame_index, frames.t_ns));
    }
    work.result.status = FrameStatus::DroppedMissingImage;
    return;
  }
  work.observations = frontend_->process(frames, prediction);
  work.observations.t_ns = frames.t_ns;
  work.observations.frame_index = frames.frame_index;
  work.result.frontend_times = frontend_->last_times();
  work.result.used_prediction = prediction != nullptr;
  work.result.tracked_points.clear();
  for (const auto& cam : work.observations.cams) work.result.tracked_points.push_back(cam.size());
  if (config_.backend.report_landmarks && !work.observations.cams.empty()) {
    work.result.cam0_keypoints = work.observations.cams.front();
  }
  last_frontend_output_ = work.observations;
  // Basalt's skip_frames: every frame is tracked, every n-th goes to the backend.
  work.to_backend = frontend_frames_ % static_cast<std::size_t>(config_.skip_frames) == 0;
  ++frontend_frames_;
  if (!work.to_backend) work.result.status = FrameStatus::FrontendOnly;
}

void Odometry::feed_estimator(const ImuSample& sample) {
  estimator_->add_imu(sample);
  if (first_imu_t_ns_ == INT64_MIN) first_imu_t_ns_ = sample.t_ns;
  estimator_imu_t_ns_ = sample.t_ns;
  backend_imu_t_ns_.store(sample.t_ns);
  imu_since_last_frame_.push_back(sample);
}

void Odometry::run_backend(Work&& work) {
  if (!work.to_backend) {
    publish(std::move(work));
    return;
  }
  const int64_t t_ns = work.result.t_ns;
  // The estimator integrates from each frame to the next: the IMU must span the frame's time.
  std::string no_imu;
  if (first_imu_t_ns_ == INT64_MIN) {
    no_imu = "no IMU sample has come before it";
  } else if (first_imu_t_ns_ > t_ns) {
    no_imu = fmt::format("the IMU starts after it (first sample t_ns {}, {:.3f} s later)", first_imu_t_ns_,
                         ns_to_s(first_imu_t_ns_ - t_ns));
  } else if (estimator_imu_t_ns_ < t_ns) {
    no_imu = fmt::format("the IMU ends before it (last sample t_ns {})", estimator_imu_t_ns_);
  }
  if (!no_imu.empty()) {
    // A recording whose IMU stops a minute early would print a line per frame; the count is in
    // the results (and summary.json) anyway.
    constexpr std::size_t kListed = 5;
    if (++frames_without_imu_ <= kListed) {
      warn(fmt::format("frame #{} (t_ns {}): {}: frame dropped{}", work.result.frame_index, t_ns, no_imu,
                       frames_without_imu_ == kListed ? " (further frames without IMU are counted, not listed)" : ""));
    }
    work.result.status = FrameStatus::DroppedNoImu;
    publish(std::move(work));
    return;
  }
  backend_frame_index_.store(work.result.frame_index);
  backend_frame_t_ns_.store(t_ns);
  backend_stage_.store(BackendStage::Estimating);
  const auto start = std::chrono::steady_clock::now();
  std::optional<backend::PoseEstimate> pose;
  try {
    pose = estimator_->add_frame(work.observations);
  } catch (const Error& e) {
    // As the Monado fork: a numerical failure resets the estimator instead of ending the run.
    warn(fmt::format("frame #{} (t_ns {}): the estimator failed ({}): reset, it starts again at the next frame",
                     work.result.frame_index, t_ns, e.what()));
    work.result.status = FrameStatus::BackendFailed;
    reset_estimator(fmt::format("estimator reset at t_ns {}: {}", t_ns, e.what()));
  }
  work.result.backend_ms = ms_since(start);
  while (!imu_since_last_frame_.empty() && imu_since_last_frame_.front().t_ns < t_ns) imu_since_last_frame_.pop_front();
  if (pose) {
    work.result.num_landmarks = pose->num_landmarks;
    work.result.is_keyframe = pose->is_keyframe;
    work.result.pose = std::move(pose);
    std::lock_guard lock(results_mutex_);
    health_ = {HealthState::Tracking, ""};
  }
  work.result.segment = segment_;
  watch_vision(work.result);
  if (work.result.status == FrameStatus::Processed) {
    if (work.result.pose) depth_guess_m_.store(estimator_->average_depth_m());
    last_backend_observations_ = work.observations;
    if (!config_.synchronous && config_.predict_keypoints) publish_prediction(work.observations);
  }
  publish(std::move(work));
}

void Odometry::publish(Work&& work) {
  ++progress_;
  work.result.end_to_end_ms = ms_since(work.pushed_at);
  // The backend's frames got their health in watch_vision(); the others get it here.
  if (work.result.status != FrameStatus::Processed && work.result.status != FrameStatus::BackendFailed) {
    work.result.health = classify_frame(work.result, config_.health, vision_started_, work.result.health_reason);
  }
  // A pose keeps the segment of the estimator that made it (set before any reset it caused).
  if (!work.result.pose) work.result.segment = segment_;
  {
    std::lock_guard lock(results_mutex_);
    results_.push_back(std::move(work.result));
  }
  if (!config_.synchronous && config_.max_frames_in_flight > 0) {
    {
      std::lock_guard lock(flight_mutex_);
      --frames_in_flight_;
    }
    flight_cv_.notify_all();
  }
}

void Odometry::frontend_loop() {
  try {
    while (auto work = frame_queue_->pop()) {
      frontend_frame_index_.store(work->result.frame_index);
      frontend_stage_.store(FrontendStage::Tracking);
      const std::optional<KeypointsPerCamera> prediction =
          take_prediction(work->result.t_ns, work->result.status == FrameStatus::Processed);
      run_frontend(*work, prediction ? &*prediction : nullptr);
      ++progress_;
      frontend_stage_.store(FrontendStage::HandingOver);
      if (!inbox_->push_frame(std::move(*work))) break;
      ++progress_;
      frontend_stage_.store(FrontendStage::WaitingForFrame);
    }
  } catch (...) {
    fail_thread(std::current_exception());
  }
  mark_done(frontend_done_);
}

void Odometry::backend_loop() {
  try {
    std::optional<Work> pending;  // a frame waiting for the IMU to reach its time
    while (true) {
      backend_stage_.store(pending ? BackendStage::WaitingForImu : BackendStage::WaitingForInput);
      auto item = inbox_->pop(!pending.has_value());
      ++progress_;
      if (!item) {
        if (!pending) break;
        run_backend(std::move(*pending));  // the input ended: the IMU will never reach it
        pending.reset();
        continue;
      }
      if (auto* sample = std::get_if<ImuSample>(&*item)) {
        feed_estimator(*sample);
      } else if (auto* coming = std::get_if<FrameComing>(&*item)) {
        imu_announced_t_ns_ = std::max(imu_announced_t_ns_, coming->t_ns);
      } else if (auto* request = std::get_if<PredictionRequest>(&*item)) {
        answer_prediction_request(request->t_ns);
      } else {
        pending.emplace(std::move(std::get<Work>(*item)));
        backend_frame_index_.store(pending->result.frame_index);
        backend_frame_t_ns_.store(pending->result.t_ns);
        if (config_.backend.enforce_realtime) {
          // Spec B.1: a backend that fell behind only processes the newest queued frame.
          std::deque<Work> stale = inbox_->take_stale_frames();
          if (!stale.empty()) {
            stale.push_front(std::move(*pending));
            pending.reset();
            for (Work& w : stale) {
              if (w.to_backend) w.result.status = FrameStatus::DroppedRealtime;
              w.to_backend = false;
              publish(std::move(w));
            }
            continue;
          }
        }
      }
      // Run it once the IMU reaches it, or once the producer's announcement of it has been taken
      // without the IMU reaching it: no more IMU will come for it, and run_backend() drops it.
      if (pending && (!pending->to_backend || estimator_imu_t_ns_ >= pending->result.t_ns ||
                      imu_announced_t_ns_ >= pending->result.t_ns)) {
        run_backend(std::move(*pending));
        pending.reset();
      }
    }
  } catch (...) {
    fail_thread(std::current_exception());
  }
  mark_done(backend_done_);
}

void Odometry::finish() {
  if (finished_) return;
  finished_ = true;
  if (started_ && !config_.synchronous) {
    const auto wait_done = [&](const bool& done) {
      return [&](std::chrono::milliseconds slice) {
        std::unique_lock lock(flight_mutex_);
        return flight_cv_.wait_for(lock, slice, [&] { return done; });
      };
    };
    frame_queue_->close();
    wait_watched("for the frontend to finish the queued frames", wait_done(frontend_done_));
    inbox_->close();
    wait_watched("for the backend to finish the queued frames", wait_done(backend_done_));
    join_threads();
  }
  std::lock_guard lock(error_mutex_);
  if (thread_error_) std::rethrow_exception(thread_error_);
}

std::vector<FrameResult> Odometry::take_results() {
  std::lock_guard lock(results_mutex_);
  return std::exchange(results_, {});
}

Health Odometry::health() const {
  std::lock_guard lock(results_mutex_);
  return health_;
}

}  // namespace vkvio::odometry
