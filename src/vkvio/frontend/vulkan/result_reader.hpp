// SPDX-License-Identifier: BSD-3-Clause
// Reads a Vulkan frontend frame's results from host-cached readback memory into the keypoints: the
// tracks kept, cam0's new detections with ids in the CPU frontend's order, their matches, the other
// cameras' non-overlap detections; then the epipolar check and the duplicate-track rule of cameras
// ≥ 1, on the host with the CPU frontend's own functions.
#pragma once

#include <span>
#include <vector>

#include "vkvio/core/observations.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"
#include "vkvio/frontend/rig_geometry.hpp"
#include "vkvio/frontend/vulkan/frame_layout.hpp"
#include "vkvio/frontend/vulkan/frame_state.hpp"
#include "vkvio/gpu/buffer.hpp"

namespace vkvio::frontend::vulkan {

class ResultReader {
 public:
  ResultReader(const FrameLayout& layout, const FrontendConfig& config, const RigGeometry& rig, gpu::Buffer& readback);

  /// `keypoints`: the previous frame's (those state.track_sources index), replaced by this frame's.
  /// Then call filter().
  void read(const FrameState& state, KeypointsPerCamera& keypoints, KeypointIdAllocator& ids) const;
  /// The last step of a frame's results: the epipolar check and the duplicate-track rule of cameras >= 1.
  void filter(KeypointsPerCamera& keypoints) const;

 private:
  [[nodiscard]] std::vector<NewKeypoint> fresh_detections(const std::byte* base, std::size_t cam) const;
  void read_matches(const std::byte* base, const FrameState& state, std::size_t first_new,
                    KeypointsPerCamera& keypoints) const;
  /// Drops from `fresh` (camera `cam`'s non-overlap detections) those in a cell that one of
  /// `points` (the camera's matches of this frame) occupies.
  void drop_matched_cells(std::vector<NewKeypoint>& fresh, std::size_t cam, std::span<const Keypoint> points) const;

  const FrameLayout* layout_;
  const FrontendConfig* config_;
  const RigGeometry* rig_;
  gpu::Buffer* readback_;
};

}  // namespace vkvio::frontend::vulkan
