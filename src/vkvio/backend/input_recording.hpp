// SPDX-License-Identifier: BSD-3-Clause
// What a VioEstimator was given, in call order (IMU samples, frontend results, resets), written
// to a small binary file so that the backend can be replayed and timed without images or a
// frontend (bench/backend_replay), and a run can be reproduced bit for bit from it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "vkvio/backend/vio_estimator.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

/// One call on the estimator. Reset: the pipeline replaced the estimator by a fresh one.
struct RecordedEvent {
  enum class Kind : uint8_t { Imu = 1, Frame = 2, Reset = 3 };
  Kind kind = Kind::Imu;
  ImuSample imu;            ///< Kind::Imu
  FrameObservations frame;  ///< Kind::Frame (keypoint scores are not kept: the backend ignores them)
};

struct StampedGroundTruth {
  int64_t t_ns = 0;
  SE3d T_world_imu;
};

struct BackendRecording {
  int num_cameras = 0;
  std::vector<RecordedEvent> events;
  std::vector<StampedGroundTruth> ground_truth;  ///< may be empty

  [[nodiscard]] std::size_t num_frames() const;
};

/// Throws vkvio::Error naming the file when it cannot be written.
void write_recording(const std::filesystem::path& path, const BackendRecording& recording);
/// Throws vkvio::Error naming the file and what is wrong (not a recording, other version,
/// truncated, bad camera count).
[[nodiscard]] BackendRecording read_recording(const std::filesystem::path& path);

/// A VioEstimator that forwards every call to `inner` and appends the inputs to `out` (which must
/// outlive it). Several in turn may share one recording: each one after the first appends a Reset
/// (a pipeline that replaces a failed estimator), so that a replay replaces its estimator there too.
class RecordingEstimator final : public VioEstimator {
 public:
  RecordingEstimator(std::unique_ptr<VioEstimator> inner, BackendRecording& out);

  void add_imu(const ImuSample& raw) override;
  std::optional<PoseEstimate> add_frame(const FrameObservations& observations) override;
  [[nodiscard]] KeypointsPerCamera predict_keypoints(const FrameObservations& last, int64_t t_next_ns) const override {
    return inner_->predict_keypoints(last, t_next_ns);
  }
  [[nodiscard]] double average_depth_m() const override { return inner_->average_depth_m(); }

 private:
  std::unique_ptr<VioEstimator> inner_;
  BackendRecording& out_;
};

}  // namespace vkvio::backend
