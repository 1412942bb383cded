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

  /// Every camera's image to where the GPU reads level 0, in pieces over all cores: as 8-bit pixels
  /// when `try_8bit` and every pixel's low byte is 0 (8-bit content, as from 8-bit PNGs), else as
  /// they are. Returns the format the GPU is to read.
  InputFormat write_images(const FrameSet& frames, bool try_8bit);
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
  void cut_into_pieces(const FrameSet& frames);
  /// Writes every piece as 8-bit pixels; whether all of them were 8-bit content.
  bool narrow_pieces();

  /// The frame's images cut into pieces written in parallel (kept to avoid reallocating).
  struct Piece {
    const uint16_t* source;   ///< the piece's first pixel in the frame's image
    std::byte* destination;   ///< the camera's level 0 in upload memory
    std::size_t first_pixel;  ///< of the piece in the camera's image
    std::size_t pixels;
  };
  std::vector<Piece> pieces_;
  std::vector<uint8_t> piece_is_8bit_;  ///< per piece, from narrow_pieces()
};

}  // namespace vkvio::frontend::vulkan
