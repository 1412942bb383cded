// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/frame_layout.hpp"

#include <vulkan/vulkan.h>

#include <algorithm>
#include <utility>

#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"

namespace vkvio::frontend::vulkan {
namespace {

uint64_t align_up(uint64_t value, uint64_t alignment) { return (value + alignment - 1) / alignment * alignment; }

}  // namespace

uint64_t FrameLayout::occupancy_bytes() const { return std::max<uint64_t>(4, uint64_t{total_cells} * 4); }

uint64_t FrameLayout::jobs_bytes() const { return uint64_t{2 * image_sizes.size()} * sizeof(TrackParams); }

uint32_t FrameLayout::input_index(int cam) const {
  return static_cast<uint32_t>(upload_inputs / sizeof(TrackInput)) + static_cast<uint32_t>(cam) * points_capacity;
}

uint32_t FrameLayout::track_output_index(int cam) const {
  return static_cast<uint32_t>(results_tracks / sizeof(TrackOutput)) + static_cast<uint32_t>(cam) * points_capacity;
}

uint32_t FrameLayout::match_output_index(int cam) const {
  return static_cast<uint32_t>(results_matches / sizeof(TrackOutput)) + static_cast<uint32_t>(cam) * cells0() * k;
}

FrameLayout make_frame_layout(const std::vector<Eigen::Vector2i>& image_sizes, const FrontendConfig& config) {
  FrameLayout l;
  const std::size_t num_cams = image_sizes.size();
  std::vector<std::pair<int, int>> sizes;
  for (const Eigen::Vector2i& size : image_sizes) {
    sizes.emplace_back(size.x(), size.y());
    l.image_sizes.push_back(size);
    l.grids.push_back(make_cell_grid(size.x(), size.y(), config.detection_grid_size_px));
  }
  l.atlas = PyramidAtlas(sizes, config.pyramid_levels + 1);
  l.atlas_half_elements = static_cast<uint32_t>(l.atlas.total_elements());
  l.k = static_cast<uint32_t>(config.detection_num_points_cell);
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    l.cell_offset.push_back(l.total_cells);
    l.total_cells += static_cast<uint32_t>(l.grids[cam].num_cells());
  }
  // Tracks only ever come from detections (≤ k per cell per frame and camera); eight frames' worth
  // of detections is far more than survive, and an overflow is reported, not truncated.
  l.points_capacity = std::max<uint32_t>(4096, 8 * l.total_cells * l.k);
  const uint32_t cells0 = l.cells0();

  l.upload_inputs = align_up(l.atlas.level0_upload_bytes(), 256);
  l.upload_occupancy = align_up(l.upload_inputs + uint64_t{num_cams} * l.points_capacity * sizeof(TrackInput), 256);
  l.upload_jobs = align_up(l.upload_occupancy + std::max<uint64_t>(4, uint64_t{l.total_cells} * 4), 256);
  l.upload_indirect = align_up(l.upload_jobs + l.jobs_bytes(), 256);
  l.upload_bytes = l.upload_indirect + uint64_t{num_cams + 1} * sizeof(VkDispatchIndirectCommand);
  l.results_tracks = 0;
  l.results_detections = align_up(uint64_t{num_cams} * l.points_capacity * sizeof(TrackOutput), 256);
  l.results_matches = align_up(l.results_detections + uint64_t{l.total_cells} * l.k * sizeof(DetectionSlot), 256);
  l.results_bytes = l.results_matches + std::max<uint64_t>(16, uint64_t{num_cams} * cells0 * l.k * sizeof(TrackOutput));

  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    l.num_masks.push_back(static_cast<uint32_t>(cam < config.masks.size() ? config.masks[cam].size() : 0));
    l.mask_stride = std::max(l.mask_stride, l.num_masks.back());
  }
  l.mask_rects.assign(num_cams * l.mask_stride * 4, 0.0f);
  for (std::size_t cam = 0; cam < num_cams; ++cam) {
    l.mask_offset.push_back(static_cast<uint32_t>(cam) * l.mask_stride);
    for (uint32_t m = 0; m < l.num_masks[cam]; ++m) {
      const MaskRect& rect = config.masks[cam][m];
      const std::size_t at = (cam * l.mask_stride + m) * 4;
      l.mask_rects[at] = rect.x;
      l.mask_rects[at + 1] = rect.y;
      l.mask_rects[at + 2] = rect.w;
      l.mask_rects[at + 3] = rect.h;
    }
  }
  l.batch_nonoverlap = true;
  for (std::size_t cam = 2; cam < num_cams; ++cam) {
    l.batch_nonoverlap = l.batch_nonoverlap && l.image_sizes[cam] == l.image_sizes[1];
  }
  return l;
}

TrackParams track_job(const FrameLayout& l, const FrontendConfig& config, int ref_cam, int tgt_cam, uint32_t ref_base,
                      uint32_t tgt_base) {
  TrackParams p{};
  p.ref_offset = ref_base + l.atlas.level_offset(ref_cam, 0);
  p.tgt_offset = tgt_base + l.atlas.level_offset(tgt_cam, 0);
  p.width0 = static_cast<uint32_t>(l.atlas.width(ref_cam));
  p.height0 = static_cast<uint32_t>(l.atlas.height(ref_cam));
  p.tgt_width0 = static_cast<uint32_t>(l.atlas.width(tgt_cam));
  p.tgt_height0 = static_cast<uint32_t>(l.atlas.height(tgt_cam));
  p.top_level = static_cast<uint32_t>(config.pyramid_levels);
  p.max_iterations = static_cast<uint32_t>(config.max_iterations);
  p.max_recovered_dist2 = config.max_recovered_dist2_px2;
  const auto tgt = static_cast<std::size_t>(tgt_cam);
  const CellGrid& grid = l.grids[tgt];
  // Camera 0's occupancy feeds its detection; the others' only the non-overlap detection.
  p.mark_occupancy = (tgt_cam == 0 || config.detection_nonoverlap) && grid.num_cells() > 0 ? 1u : 0u;
  p.occupancy_offset = l.cell_offset[tgt];
  p.grid_x_start = static_cast<uint32_t>(grid.x_start);
  p.grid_y_start = static_cast<uint32_t>(grid.y_start);
  p.grid_cell_px = static_cast<uint32_t>(std::max(grid.cell_px, 1));
  p.grid_cols = static_cast<uint32_t>(grid.cols);
  p.grid_rows = static_cast<uint32_t>(grid.rows);
  p.tgt_mask_offset = l.mask_offset[tgt];
  p.tgt_num_masks = l.num_masks[tgt];
  return p;
}

DetectParams detect_job(const FrameLayout& l, const FrontendConfig& config, int cam, int parity) {
  const auto c = static_cast<std::size_t>(cam);
  DetectParams p = grid_detect_params(l.grids[c], l.atlas.width(cam), l.atlas.height(cam), config);
  p.image_offset = l.atlas_base(parity) + l.atlas.level_offset(cam, 0);
  p.num_masks = l.num_masks[c];
  p.mask_offset = l.mask_offset[c];
  p.occupancy_offset = l.cell_offset[c];
  p.output_offset = static_cast<uint32_t>(l.results_detections / sizeof(DetectionSlot)) + l.cell_offset[c] * l.k;
  return p;
}

DetectParams batched_nonoverlap_job(const FrameLayout& l, const FrontendConfig& config, int parity) {
  DetectParams p = detect_job(l, config, 1, parity);
  if (l.num_cameras() > 2) {
    p.camera_image_step = l.atlas.level_offset(2, 0) - l.atlas.level_offset(1, 0);
    p.camera_cell_step = l.cell_offset[2] - l.cell_offset[1];
    p.camera_output_step = p.camera_cell_step * l.k;
    p.camera_mask_step = l.mask_stride;
    p.num_masks = l.mask_stride;  // padded lists: the empty rects contain nothing
  }
  return p;
}

}  // namespace vkvio::frontend::vulkan
