// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/odometry/frontend_step.hpp"

#include <fmt/core.h>

#include <utility>

#include "vkvio/core/error.hpp"

namespace vkvio::odometry {

FrontendStep::FrontendStep(std::unique_ptr<frontend::Frontend> frontend, int skip_frames, const WarningSink& warn,
                           bool keep_cam0_keypoints)
    : frontend_(std::move(frontend)),
      skip_frames_(static_cast<std::size_t>(skip_frames)),
      warn_(warn),
      keep_cam0_keypoints_(keep_cam0_keypoints) {
  VKVIO_ENSURE(frontend_ != nullptr, "odometry needs a frontend{}", "");
}

void FrontendStep::run(FrameWork& work, const KeypointsPerCamera* prediction, double depth_guess_m) {
  if (work.result.status != FrameStatus::Processed) return;
  if (depth_guess_m > 0) frontend_->set_depth_guess_m(depth_guess_m);
  FrameSet frames = std::move(work.frames);
  work.frames = FrameSet{};
  bool missing = frames.images.empty();
  for (std::size_t cam = 0; cam < frames.images.size() && !missing; ++cam) {
    if (frames.images[cam].empty()) {
      missing = true;
      emit_warning(warn_, fmt::format("frame #{} (t_ns {}): camera {} has no image: frame dropped, the IMU carries on",
                                      frames.frame_index, frames.t_ns, cam));
    }
  }
  if (missing) {
    if (frames.images.empty()) {
      emit_warning(warn_,
                   fmt::format("frame #{} (t_ns {}) has no images: frame dropped", frames.frame_index, frames.t_ns));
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
  if (keep_cam0_keypoints_ && !work.observations.cams.empty())
    work.result.cam0_keypoints = work.observations.cams.front();
  last_output_ = work.observations;
  // Basalt's skip_frames: every frame is tracked, every n-th goes to the backend.
  work.to_backend = tracked_frames_ % skip_frames_ == 0;
  ++tracked_frames_;
  if (!work.to_backend) work.result.status = FrameStatus::FrontendOnly;
}

}  // namespace vkvio::odometry
