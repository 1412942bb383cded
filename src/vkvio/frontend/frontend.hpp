// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>
#include <string>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/frontend/frontend_config.hpp"

namespace vkvio::frontend {

/// The contract both frontends share: same input, same ids, same positions (within float tolerance).
class Frontend {
 public:
  virtual ~Frontend() = default;
  /// Processes one synchronised frame. `predicted_px`, when given, holds per camera a guess of the
  /// new position of tracked ids (the backend's IMU prediction); ids not listed start at their
  /// previous position.
  virtual FrameObservations process(const FrameSet& frames, const KeypointsPerCamera* predicted_px = nullptr) = 0;
  /// Stage times of the last processed frame.
  [[nodiscard]] virtual const FrontendStageTimes& last_times() const = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

}  // namespace vkvio::frontend
