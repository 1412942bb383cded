// SPDX-License-Identifier: BSD-3-Clause
// The frontend step: one frame through the frontend. Frames with a missing image are dropped here
// (the IMU carries on), the backend's depth guess is handed over first, and Basalt's skip_frames
// decides which tracked frames go on to the backend.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>

#include "vkvio/core/observations.hpp"
#include "vkvio/core/warning_sink.hpp"
#include "vkvio/frontend/frontend.hpp"
#include "vkvio/odometry/frame_work.hpp"

namespace vkvio::odometry {

class FrontendStep {
 public:
  /// Throws vkvio::Error when `frontend` is null. `warn` must outlive the step.
  /// `keep_cam0_keypoints`: copy camera 0's keypoints into the result (backend.report_landmarks:
  /// the viewer and the MCAP export draw them).
  FrontendStep(std::unique_ptr<frontend::Frontend> frontend, int skip_frames, const WarningSink& warn,
               bool keep_cam0_keypoints = false);

  /// Runs the frontend on a frame that is still Processed (others pass untouched), with
  /// `prediction` if not null; `depth_guess_m` > 0 is handed to the frontend first. Throws what
  /// the frontend throws.
  void run(FrameWork& work, const KeypointsPerCamera* prediction, double depth_guess_m);

  /// The last frame's observations, which the next frame's prediction starts from.
  [[nodiscard]] const std::optional<FrameObservations>& last_output() const { return last_output_; }
  [[nodiscard]] const frontend::Frontend& frontend() const { return *frontend_; }

 private:
  std::unique_ptr<frontend::Frontend> frontend_;
  std::size_t skip_frames_;
  const WarningSink& warn_;
  bool keep_cam0_keypoints_;
  std::size_t tracked_frames_ = 0;  ///< frames the frontend has tracked
  std::optional<FrameObservations> last_output_;
};

}  // namespace vkvio::odometry
