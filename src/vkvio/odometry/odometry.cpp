// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/odometry.hpp"

#include <fmt/core.h>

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

const char* frame_status_name(FrameStatus status) {
  switch (status) {
    case FrameStatus::Processed: return "processed";
    case FrameStatus::FrontendOnly: return "frontend_only";
    case FrameStatus::DroppedMissingImage: return "dropped_missing_image";
    case FrameStatus::DroppedOutOfOrder: return "dropped_out_of_order";
    case FrameStatus::DroppedNoImu: return "dropped_no_imu";
    case FrameStatus::DroppedRealtime: return "dropped_realtime";
    case FrameStatus::BackendFailed: return "backend_failed";
  }
  return "unknown";
}

OdometryConfig OdometryConfig::from(const frontend::FrontendConfig& frontend_config,
                                    const backend::BackendConfig& backend_config) {
  OdometryConfig config;
  config.backend = backend_config;
  config.skip_frames = frontend_config.skip_frames;
  config.predict_keypoints = frontend_config.predict_with_imu;
  return config;
}

void OdometryConfig::validate() const {
  const auto require = [](bool ok, const char* field, auto value, const char* expected) {
    if (!ok) throw make_error("odometry config: {} = {} is invalid (expected {})", field, value, expected);
  };
  require(skip_frames >= 1, "skip_frames", skip_frames, ">= 1");
  require(frame_queue_capacity >= 1, "frame_queue_capacity", frame_queue_capacity, ">= 1");
  require(observation_queue_capacity >= 1, "observation_queue_capacity", observation_queue_capacity, ">= 1");
  require(imu_queue_capacity >= 1, "imu_queue_capacity", imu_queue_capacity, ">= 1");
  require(imu_gap_warning_ns > 0, "imu_gap_warning_ns", imu_gap_warning_ns, "> 0");
}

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

bool Odometry::wait_for_room_in_flight() {
  std::unique_lock lock(flight_mutex_);
  flight_cv_.wait(lock, [&] { return threads_failed_ || frames_in_flight_ < config_.max_frames_in_flight; });
  if (threads_failed_) return false;
  ++frames_in_flight_;
  return true;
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
  } else if (!inbox_->push_imu(sample)) {
    finish();  // a thread failed: rethrows its error
  }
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
  {
    std::lock_guard lock(prediction_mutex_);
    queued_frame_times_ns_.push_back(work.result.t_ns);
  }
  if (!frame_queue_->push(std::move(work))) finish();  // a thread failed: rethrows its error
}

bool Odometry::gap_between(int64_t from_t_ns, int64_t to_t_ns) {
  // One held sample standing for a whole gap says little about the motion in it, and a wrong
  // KLT start is worse than none (measured: 1 s gap, 1.8 m ATE with predictions, 1.3 cm without).
  std::lock_guard lock(prediction_mutex_);
  for (const auto& [before, after] : imu_gaps_ns_) {
    if (before < to_t_ns && after > from_t_ns) return true;
  }
  return false;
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
  last_frontend_output_ = work.observations;
  // Basalt's skip_frames: every frame is tracked, every n-th goes to the backend.
  work.to_backend = frontend_frames_ % static_cast<std::size_t>(config_.skip_frames) == 0;
  ++frontend_frames_;
  if (!work.to_backend) work.result.status = FrameStatus::FrontendOnly;
}

void Odometry::feed_estimator(const ImuSample& sample) {
  estimator_->add_imu(sample);
  estimator_imu_t_ns_ = sample.t_ns;
  imu_since_last_frame_.push_back(sample);
}

void Odometry::run_backend(Work&& work) {
  if (!work.to_backend) {
    publish(std::move(work));
    return;
  }
  const int64_t t_ns = work.result.t_ns;
  if (estimator_imu_t_ns_ < t_ns) {
    warn(fmt::format("frame #{} (t_ns {}): the IMU ends before it (last sample t_ns {}): frame dropped",
                     work.result.frame_index, t_ns, estimator_imu_t_ns_));
    work.result.status = FrameStatus::DroppedNoImu;
    publish(std::move(work));
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  std::optional<backend::PoseEstimate> pose;
  try {
    pose = estimator_->add_frame(work.observations);
  } catch (const Error& e) {
    // As the Monado fork: a numerical failure resets the estimator instead of ending the run.
    warn(fmt::format("frame #{} (t_ns {}): the estimator failed ({}): reset, it starts again at the next frame",
                     work.result.frame_index, t_ns, e.what()));
    work.result.status = FrameStatus::BackendFailed;
    estimator_ = make_estimator_();
    for (const ImuSample& s : imu_since_last_frame_) estimator_->add_imu(s);
    last_backend_observations_.reset();
    std::lock_guard lock(results_mutex_);
    health_ = {HealthState::Reinitialising, fmt::format("estimator reset at t_ns {}: {}", t_ns, e.what())};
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
  if (work.result.status == FrameStatus::Processed) {
    if (work.result.pose) depth_guess_m_.store(estimator_->average_depth_m());
    last_backend_observations_ = work.observations;
    if (!config_.synchronous && config_.predict_keypoints) publish_prediction(work.observations);
  }
  publish(std::move(work));
}

void Odometry::publish_prediction(const FrameObservations& latest) {
  int64_t target_t_ns = 0;
  {
    std::lock_guard lock(prediction_mutex_);
    if (queued_frame_times_ns_.empty()) return;  // the frontend has nothing queued to predict for
    target_t_ns = queued_frame_times_ns_.front();
  }
  if (gap_between(latest.t_ns, target_t_ns)) return;
  // The IMU up to that frame is usually queued already (it is pushed before the frame).
  while (estimator_imu_t_ns_ < target_t_ns) {
    const auto sample = inbox_->try_pop_imu();
    if (!sample) break;
    feed_estimator(*sample);
  }
  KeypointsPerCamera keypoints = estimator_->predict_keypoints(latest, target_t_ns);
  std::lock_guard lock(prediction_mutex_);
  prediction_target_t_ns_ = target_t_ns;
  prediction_ = std::move(keypoints);
}

void Odometry::answer_prediction_request(int64_t t_ns) {
  KeypointsPerCamera keypoints;
  const auto& latest = last_backend_observations_;
  if (latest && latest->t_ns < t_ns && !gap_between(latest->t_ns, t_ns)) {
    keypoints = estimator_->predict_keypoints(*latest, t_ns);
  }
  {
    std::lock_guard lock(prediction_mutex_);
    prediction_answered_t_ns_ = t_ns;
    if (has_any(keypoints)) {
      prediction_target_t_ns_ = t_ns;
      prediction_ = std::move(keypoints);
    }
  }
  prediction_cv_.notify_all();
}

std::optional<KeypointsPerCamera> Odometry::take_prediction(int64_t t_ns, bool wanted) {
  std::unique_lock lock(prediction_mutex_);
  if (!queued_frame_times_ns_.empty()) queued_frame_times_ns_.pop_front();
  if (!config_.predict_keypoints || !wanted) return std::nullopt;
  if (prediction_target_t_ns_ != t_ns) {
    lock.unlock();
    if (!inbox_->request_prediction_if_idle(t_ns)) return std::nullopt;
    lock.lock();
    // The idle backend answers within a prediction's time (well under a millisecond); the limit
    // only guards against a backend that took a frame just before the request.
    prediction_cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return prediction_answered_t_ns_ >= t_ns; });
    if (prediction_target_t_ns_ != t_ns) return std::nullopt;
  }
  prediction_target_t_ns_ = -1;
  KeypointsPerCamera keypoints = std::move(prediction_);
  prediction_ = {};
  if (!has_any(keypoints)) return std::nullopt;
  return keypoints;
}

void Odometry::publish(Work&& work) {
  work.result.end_to_end_ms = ms_since(work.pushed_at);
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
      const std::optional<KeypointsPerCamera> prediction =
          take_prediction(work->result.t_ns, work->result.status == FrameStatus::Processed);
      run_frontend(*work, prediction ? &*prediction : nullptr);
      if (!inbox_->push_frame(std::move(*work))) break;
    }
  } catch (...) {
    fail_thread(std::current_exception());
  }
}

void Odometry::backend_loop() {
  try {
    std::optional<Work> pending;  // a frame waiting for the IMU to reach its time
    while (true) {
      auto item = inbox_->pop(!pending.has_value());
      if (!item) {
        if (!pending) break;
        run_backend(std::move(*pending));  // the input ended: the IMU will never reach it
        pending.reset();
        continue;
      }
      if (auto* sample = std::get_if<ImuSample>(&*item)) {
        feed_estimator(*sample);
      } else if (auto* request = std::get_if<PredictionRequest>(&*item)) {
        answer_prediction_request(request->t_ns);
      } else {
        pending.emplace(std::move(std::get<Work>(*item)));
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
      if (pending && (!pending->to_backend || estimator_imu_t_ns_ >= pending->result.t_ns)) {
        run_backend(std::move(*pending));
        pending.reset();
      }
    }
  } catch (...) {
    fail_thread(std::current_exception());
  }
}

void Odometry::finish() {
  if (finished_) return;
  finished_ = true;
  if (started_ && !config_.synchronous) {
    frame_queue_->close();
    if (frontend_thread_.joinable()) frontend_thread_.join();
    inbox_->close();
    if (backend_thread_.joinable()) backend_thread_.join();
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
