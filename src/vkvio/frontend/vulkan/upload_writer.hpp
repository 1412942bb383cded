// SPDX-License-Identifier: BSD-3-Clause
// What the host writes into the Vulkan frontend's upload memory each frame: the images (unless a
// decoder wrote them there in place), the previous keypoints to track, the cells' occupancy seeds,
// the tracking jobs with their workgroup counts, and (with reprojection guesses) the match inputs.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/core/observations.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/rig_geometry.hpp"
#include "vkvio/frontend/vulkan/frame_layout.hpp"
#include "vkvio/frontend/vulkan/frame_state.hpp"
#include "vkvio/frontend/vulkan/vulkan_tuning.hpp"
#include "vkvio/gpu/buffer.hpp"

namespace vkvio::frontend::vulkan {

class UploadWriter {
 public:
  UploadWriter(const FrameLayout& layout, const FrontendConfig& config, const VulkanTuning& tuning,
               gpu::Buffer& upload);

  /// Copies every camera's image to where the GPU reads level 0 (in 64 KiB pieces over all cores).
  void write_images(const FrameSet& frames);
  /// Widens 8-bit images written in place (input_images8) to 16-bit pixels v << 8, in place.
  void widen_8bit_images();
  /// The previous keypoints with the backend's guesses (`predicted_px`, may be null); points whose
  /// previous position is masked are not tracked, as on the CPU. Without a previous frame, clears
  /// `keypoints`. Fills state.num_inputs and state.track_sources.
  void write_track_inputs(FrameState& state, KeypointsPerCamera& keypoints, const KeypointsPerCamera* predicted_px);
  /// Occupancy seeds: cam0 starts empty; other cameras start with the cells cam0 covers
  /// (`seen_cells(cam)`, what non-overlap detection skips), or all cells when that detection is off.
  void write_occupancy_seeds(const std::function<const std::vector<uint8_t>&(std::size_t)>& seen_cells);
  /// The tracking jobs of `part` (temporal, then matching) and their workgroup counts; fills
  /// state.temporal_groups and state.matching_groups.
  void write_track_jobs(RecordPart part, FrameState& state);
  /// With reprojection guesses: cam0's new detections (in `readback`), reprojected into each other
  /// camera at `depth_m`, as that camera's match inputs; fills state.match_sources.
  void write_match_inputs(gpu::Buffer& readback, const RigGeometry& rig, double depth_m, FrameState& state);

 private:
  const FrameLayout* layout_;
  const FrontendConfig* config_;
  const VulkanTuning* tuning_;
  gpu::Buffer* upload_;
  /// The frame's image memcpy, cut into pieces copied in parallel (kept to avoid reallocating).
  struct Piece {
    const std::byte* source;
    std::byte* destination;
    std::size_t bytes;
  };
  std::vector<Piece> pieces_;
};

}  // namespace vkvio::frontend::vulkan
