// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/frontend/frontend_config.hpp"

namespace vkvio::frontend {

/// The contract both frontends share: same input, same ids, same positions (within float tolerance).
/// What does not depend on where the work runs is written once (frontend_contract.hpp), and one
/// test suite runs over both frontends (tests/frontend_contract/).
class Frontend {
 public:
  virtual ~Frontend() = default;
  /// Processes one synchronised frame. `predicted_px`, when given, holds per camera a guess of the
  /// new position of tracked ids (the backend's IMU prediction); ids not listed start at their
  /// previous position. A frame with a missing (empty) image is skipped as Basalt does: the
  /// result has no keypoints and the state stays at the last complete frame. A wrong number of
  /// images, or an image size that differs from the calibration's resolution (where it gives one)
  /// or changes within the sequence, throws vkvio::Error naming the frame and camera.
  virtual FrameObservations process(const FrameSet& frames, const KeypointsPerCamera* predicted_px = nullptr) = 0;
  /// The backend's average scene depth (backend::VioEstimator::average_depth_m()), which the
  /// pipeline hands over before each frame: the depth of REPROJ_AVG_DEPTH matching guesses and of
  /// the non-overlap cell masks; until set, config.matching_default_depth_m. Non-finite or
  /// non-positive depths are ignored.
  virtual void set_depth_guess_m(double depth_m) = 0;
  /// Stage times of the last processed frame.
  [[nodiscard]] virtual const FrontendStageTimes& last_times() const = 0;
  /// "cpu", "vulkan": the kind make_frontend() builds it by.
  [[nodiscard]] virtual std::string name() const = 0;
  /// What it runs on: the CPU's model name, the GPU's name.
  [[nodiscard]] virtual std::string device_name() const = 0;
  /// What the host time of a frame (FrontendStageTimes::total_ms) is made of: per step, its mean ms
  /// over the complete frames so far, for benchmarks of the whole pipeline; empty where the frontend
  /// does not split it. Not while process() runs on another thread.
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> host_step_means_ms() const { return {}; }
};

}  // namespace vkvio::frontend
