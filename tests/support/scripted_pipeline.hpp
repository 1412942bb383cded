// SPDX-License-Identifier: BSD-3-Clause
// A scripted frontend and estimator for the odometry pipeline's tests: plumbing, threads, faults.
// The frontend gives one keypoint per camera (id = frame index); the estimator's pose is a
// deterministic function of the IMU it got, in its order, and it insists on Basalt's input contract.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry::scripted {

using Vec3 = Eigen::Vector3d;

constexpr int64_t kFramePeriodNs = 50'000'000;  // 20 Hz
constexpr int64_t kImuPeriodNs = 5'000'000;     // 200 Hz

/// One keypoint per camera, id = frame index; remembers what it was given.
class ScriptedFrontend final : public frontend::Frontend {
 public:
  struct Shared {
    std::mutex mutex;
    std::vector<bool> got_prediction;
    /// Per frame: the id of camera 0's first predicted keypoint (the scripted estimator predicts
    /// the ids of the frame it predicts from, i.e. that frame's index), -1 without a prediction.
    std::vector<int64_t> predicted_from;
    /// Called as each frame starts (under `mutex`), with its index.
    std::function<void(std::size_t)> on_start;
    std::vector<std::size_t> featureless_frames;  ///< frames returned without keypoints
    std::vector<double> depth_guesses_m;          ///< each set_depth_guess_m(), in order
    std::size_t throw_at_frame = SIZE_MAX;
    int sleep_ms = 0;
    std::size_t stall_at_frame = SIZE_MAX;  ///< sleeps stall_ms on this frame (a stuck stage)
    int stall_ms = 0;
  };
  explicit ScriptedFrontend(std::shared_ptr<Shared> shared) : shared_(std::move(shared)) {}

  FrameObservations process(const FrameSet& frames, const KeypointsPerCamera* predicted_px) override {
    std::lock_guard lock(shared_->mutex);
    if (shared_->on_start) shared_->on_start(frames.frame_index);
    if (shared_->sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(shared_->sleep_ms));
    if (frames.frame_index == shared_->throw_at_frame) throw Error("frontend: image 3 has the wrong size");
    if (frames.frame_index == shared_->stall_at_frame)
      std::this_thread::sleep_for(std::chrono::milliseconds(shared_->stall_ms));
    shared_->got_prediction.push_back(predicted_px != nullptr);
    const bool any = predicted_px != nullptr && !predicted_px->empty() && !predicted_px->front().empty();
    shared_->predicted_from.push_back(any ? static_cast<int64_t>(predicted_px->front().front().id) : -1);
    FrameObservations obs;
    obs.t_ns = frames.t_ns;
    obs.frame_index = frames.frame_index;
    obs.cams.resize(frames.images.size());
    const bool featureless = std::find(shared_->featureless_frames.begin(), shared_->featureless_frames.end(),
                                       frames.frame_index) != shared_->featureless_frames.end();
    if (!featureless) {
      for (auto& cam : obs.cams) cam.push_back({frames.frame_index, Eigen::Vector2f(1, 2), 0});
    }
    times_.total_ms = 1.0;
    return obs;
  }
  void set_depth_guess_m(double depth_m) override {
    std::lock_guard lock(shared_->mutex);
    shared_->depth_guesses_m.push_back(depth_m);
  }
  [[nodiscard]] const FrontendStageTimes& last_times() const override { return times_; }
  [[nodiscard]] std::string name() const override { return "scripted"; }
  [[nodiscard]] std::string device_name() const override { return "script"; }

 private:
  std::shared_ptr<Shared> shared_;
  FrontendStageTimes times_;
};

/// Integrates accel.x twice with the samples it got (a deterministic function of the IMU and its
/// order) and insists on Basalt's input contract: IMU in time order and reaching each frame.
class ScriptedEstimator final : public backend::VioEstimator {
 public:
  struct Shared {
    std::atomic<int> instances{0};
    std::atomic<int> frames{0};
    std::vector<int64_t> fail_at_t_ns;
    int64_t throw_std_at_t_ns = -1;  ///< a non-vkvio exception (a bug, not a numerical failure)
    int sleep_ms = 0;
    int64_t stall_at_t_ns = -1;  ///< sleeps stall_ms on this frame (a stuck stage)
    int stall_ms = 0;
    std::vector<std::size_t> no_landmark_frames;  ///< poses with 0 landmarks (vision gave nothing)
    /// Called as each frame reaches add_frame(), with its index (on the backend's thread).
    std::function<void(std::size_t)> on_frame;
  };
  explicit ScriptedEstimator(std::shared_ptr<Shared> shared) : shared_(std::move(shared)) { ++shared_->instances; }

  void add_imu(const ImuSample& raw) override {
    if (raw.t_ns <= last_imu_t_ns_) throw Error("IMU out of order");
    if (!raw.accel_m_s2.allFinite()) throw Error("non-finite IMU");
    imu_.push_back(raw);
    last_imu_t_ns_ = raw.t_ns;
  }
  std::optional<backend::PoseEstimate> add_frame(const FrameObservations& observations) override {
    if (last_imu_t_ns_ < observations.t_ns) throw Error("IMU does not reach the frame");
    for (int64_t t : shared_->fail_at_t_ns) {
      if (t == observations.t_ns) throw Error("numerical failure");
    }
    if (observations.t_ns == shared_->throw_std_at_t_ns) throw std::logic_error("estimator bug");
    if (observations.t_ns == shared_->stall_at_t_ns)
      std::this_thread::sleep_for(std::chrono::milliseconds(shared_->stall_ms));
    ++shared_->frames;
    if (shared_->on_frame) shared_->on_frame(observations.frame_index);
    if (shared_->sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(shared_->sleep_ms));
    if (!initialised_) {  // like Basalt, the first frame only initialises
      initialised_ = true;
      return std::nullopt;
    }
    backend::PoseEstimate pose;
    pose.t_ns = observations.t_ns;
    // Uses the samples up to the frame only: the pipeline may already have delivered later ones.
    double velocity = 0, position = 0;
    for (std::size_t k = 1; k < imu_.size() && imu_[k].t_ns <= observations.t_ns; ++k) {
      const double dt = (imu_[k].t_ns - imu_[k - 1].t_ns) * 1e-9;
      velocity += imu_[k].accel_m_s2.x() * dt;
      position += velocity * dt;
    }
    pose.T_world_imu.translation() = Vec3(position, static_cast<double>(observations.cams[0].size()), 0);
    const auto& none = shared_->no_landmark_frames;
    pose.num_landmarks = std::find(none.begin(), none.end(), observations.frame_index) != none.end() ? 0 : 7;
    pose.is_keyframe = observations.frame_index % 5 == 0;
    return pose;
  }
  [[nodiscard]] KeypointsPerCamera predict_keypoints(const FrameObservations& last, int64_t) const override {
    KeypointsPerCamera kp(last.cams.size());
    if (initialised_) {
      for (std::size_t c = 0; c < last.cams.size(); ++c) kp[c] = last.cams[c];
    }
    return kp;
  }
  [[nodiscard]] double average_depth_m() const override { return 2.0; }

 private:
  std::shared_ptr<Shared> shared_;
  int64_t last_imu_t_ns_ = INT64_MIN;
  std::vector<ImuSample> imu_;
  bool initialised_ = false;
};

inline FrameSet make_frames(std::size_t index, int num_cams = 2) {
  FrameSet frames;
  frames.frame_index = index;
  frames.t_ns = 1'000'000'000 + static_cast<int64_t>(index) * kFramePeriodNs;
  for (int c = 0; c < num_cams; ++c) frames.images.emplace_back(8, 8);
  return frames;
}

inline ImuSample make_imu(int64_t t_ns) {
  const double t = t_ns * 1e-9;
  return {t_ns, Vec3(0.1, 0, 0), Vec3(std::sin(3 * t), 0.2, 9.81)};
}

struct Harness {
  std::shared_ptr<ScriptedFrontend::Shared> fe = std::make_shared<ScriptedFrontend::Shared>();
  std::shared_ptr<ScriptedEstimator::Shared> be = std::make_shared<ScriptedEstimator::Shared>();
  std::shared_ptr<std::vector<std::string>> warnings = std::make_shared<std::vector<std::string>>();
  std::shared_ptr<std::mutex> warnings_mutex = std::make_shared<std::mutex>();
  OdometryConfig config;

  Harness(bool synchronous) {
    config.synchronous = synchronous;
    config.on_warning = [w = warnings, m = warnings_mutex](const std::string& line) {
      std::lock_guard lock(*m);
      w->push_back(line);
    };
  }
  std::unique_ptr<Odometry> make() {
    return std::make_unique<Odometry>(config, std::make_unique<ScriptedFrontend>(fe),
                                      [be = be] { return std::make_unique<ScriptedEstimator>(be); });
  }
  bool warned(const std::string& needle) const {
    std::lock_guard lock(*warnings_mutex);
    for (const auto& w : *warnings) {
      if (w.find(needle) != std::string::npos) return true;
    }
    return false;
  }
};

/// Plays `num_frames` frames with the IMU pushed up to the first sample at or after each frame
/// (the contract) and returns every result.
inline std::vector<FrameResult> play(Odometry& odo, std::size_t num_frames, std::vector<ImuSample> imu,
                                     const std::function<void(FrameSet&)>& edit = {}) {
  std::size_t next_imu = 0;
  for (std::size_t i = 0; i < num_frames; ++i) {
    FrameSet frames = make_frames(i);
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frames.t_ns)) {
      odo.push_imu(imu[next_imu++]);
    }
    if (edit) edit(frames);
    odo.push_frame_set(std::move(frames));
  }
  odo.finish();
  return odo.take_results();
}

inline std::vector<ImuSample> regular_imu(int64_t t0_ns, int64_t t1_ns, int64_t period_ns = kImuPeriodNs) {
  std::vector<ImuSample> imu;
  for (int64_t t = t0_ns; t <= t1_ns; t += period_ns) imu.push_back(make_imu(t));
  return imu;
}

inline const int64_t kStart = 1'000'000'000 - 20'000'000;
inline const int64_t kEnd = 1'000'000'000 + 40 * kFramePeriodNs;

}  // namespace vkvio::odometry::scripted
