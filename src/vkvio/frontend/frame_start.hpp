// SPDX-License-Identifier: BSD-3-Clause
// The start of every Frontend::process, shared by the CPU and the Vulkan frontend so that both
// reject and skip frames identically.
#pragma once

#include <cstddef>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/observations.hpp"

namespace vkvio::frontend {

/// The frame's observations (its time, index and one empty keypoint list per camera) and whether
/// every image is present: Basalt skips incomplete frames, and tracking resumes from the last
/// complete one.
struct FrameStart {
  FrameObservations observations;
  bool complete = false;
};

/// Throws vkvio::Error naming the frame when it does not hold one image per calibrated camera.
FrameStart start_frame(const FrameSet& frames, std::size_t num_cameras);

}  // namespace vkvio::frontend
