// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/frame_start.hpp"

#include <algorithm>

#include "vkvio/core/error.hpp"

namespace vkvio::frontend {

FrameStart start_frame(const FrameSet& frames, std::size_t num_cameras) {
  if (frames.num_cameras() != num_cameras) {
    throw make_error("frame {} (t_ns {}): {} images for a calibration of {} cameras", frames.frame_index, frames.t_ns,
                     frames.num_cameras(), num_cameras);
  }
  FrameStart start;
  start.observations.t_ns = frames.t_ns;
  start.observations.frame_index = frames.frame_index;
  start.observations.cams.resize(num_cameras);
  start.complete = std::none_of(frames.images.begin(), frames.images.end(), [](const Image16& im) { return im.empty(); });
  return start;
}

}  // namespace vkvio::frontend
