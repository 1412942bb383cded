// SPDX-License-Identifier: BSD-3-Clause
// Where everything of a Vulkan frontend frame lives, for the sequence's image sizes and the config:
// the pyramid atlas (two halves, this frame's and the previous one's), the byte ranges inside the
// upload and result buffers, the detection cells and the mask lists, and the per-pass parameters
// derived from them. Pure arithmetic, no GPU: tested on its own (frame_layout_test.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/vulkan/pyramid_atlas.hpp"
#include "vkvio/frontend/vulkan/shaders/include/pass_params.h"

namespace vkvio::frontend::vulkan {

struct FrameLayout {
  std::vector<Eigen::Vector2i> image_sizes;  ///< per camera, level 0
  std::vector<CellGrid> grids;               ///< per camera, the detection cells
  PyramidAtlas atlas;
  uint32_t atlas_half_elements = 0;   ///< where the second frame's pyramids start
  std::vector<uint32_t> cell_offset;  ///< per camera, first cell in the occupancy buffer
  uint32_t total_cells = 0;
  uint32_t points_capacity = 0;  ///< tracked points per camera
  uint32_t k = 1;                ///< detection slots per cell
  // Byte offsets inside the upload buffer (level 0 of every camera starts at 0).
  uint64_t upload_inputs = 0, upload_occupancy = 0, upload_jobs = 0;
  uint64_t upload_indirect = 0;  ///< VkDispatchIndirectCommand: every camera's tracking, then each camera's
  uint64_t upload_bytes = 0;
  // Byte offsets inside the results buffer (and the readback buffer, laid out alike).
  uint64_t results_tracks = 0, results_detections = 0, results_matches = 0;
  uint64_t results_bytes = 0;
  /// Every camera's mask list padded (with empty rects, which contain nothing) to one length,
  /// `mask_stride`, so that cameras of one size can share a detection dispatch; x, y, w, h each.
  std::vector<float> mask_rects;
  std::vector<uint32_t> mask_offset, num_masks;
  uint32_t mask_stride = 0;
  bool batch_nonoverlap = false;  ///< cameras ≥ 1 have one size: their detection is one dispatch

  [[nodiscard]] int num_cameras() const { return static_cast<int>(image_sizes.size()); }
  [[nodiscard]] uint32_t cells0() const { return static_cast<uint32_t>(grids[0].num_cells()); }
  /// Element offset in the atlas of the half that holds the pyramids of frame parity `parity`.
  [[nodiscard]] uint32_t atlas_base(int parity) const { return parity == 0 ? 0 : atlas_half_elements; }
  [[nodiscard]] uint64_t occupancy_bytes() const;
  /// Bytes of the tracking jobs in the upload buffer: every camera's temporal tracking, then the
  /// matching of cam0 into each other camera.
  [[nodiscard]] uint64_t jobs_bytes() const;
  /// Tracking inputs (TrackInput) of camera `cam` and its results (TrackOutput), as element indices.
  [[nodiscard]] uint32_t input_index(int cam) const;
  [[nodiscard]] uint32_t track_output_index(int cam) const;
  [[nodiscard]] uint32_t match_output_index(int cam) const;
};

/// The layout of a sequence of `image_sizes` (per camera, level 0) under `config`.
[[nodiscard]] FrameLayout make_frame_layout(const std::vector<Eigen::Vector2i>& image_sizes,
                                            const FrontendConfig& config);

/// The tracking job of points of camera `ref_cam` (pyramids at atlas element `ref_base`) into camera
/// `tgt_cam` (at `tgt_base`); the caller sets the points, inputs and outputs.
[[nodiscard]] TrackParams track_job(const FrameLayout& layout, const FrontendConfig& config, int ref_cam, int tgt_cam,
                                    uint32_t ref_base, uint32_t tgt_base);
/// The detection job of camera `cam` on the pyramids of frame parity `parity`.
[[nodiscard]] DetectParams detect_job(const FrameLayout& layout, const FrontendConfig& config, int cam, int parity);
/// The detection job of every camera ≥ 1 in one dispatch (they share one size: batch_nonoverlap).
[[nodiscard]] DetectParams batched_nonoverlap_job(const FrameLayout& layout, const FrontendConfig& config, int parity);

}  // namespace vkvio::frontend::vulkan
