// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/vulkan/shaders/include/pass_params.h"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/compute_pipeline.hpp"
#include "vkvio/gpu/context.hpp"

namespace vkvio::frontend::vulkan {

/// The detection grid is the frontends' shared one (cell_grid.hpp); these names stay for the tests.
using DetectionGrid = CellGrid;
inline DetectionGrid make_detection_grid(int width, int height, int cell_px) {
  return make_cell_grid(width, height, cell_px);
}

/// The detector's parameters that follow from one camera's image size, its grid and the config
/// (thresholds, border, safe radius); buffer offsets and masks are the caller's.
DetectParams grid_detect_params(const CellGrid& grid, int width, int height, const FrontendConfig& config);

/// One detection slot as the shader writes it: position packed x | y << 16, score 0 = empty.
struct DetectionSlot {
  uint32_t packed_px;
  uint32_t score;
  [[nodiscard]] int x() const { return static_cast<int>(packed_px & 0xFFFFu); }
  [[nodiscard]] int y() const { return static_cast<int>(packed_px >> 16); }
};
static_assert(sizeof(DetectionSlot) == 8, "matches uvec2 in detect_fast.comp");

/// Grid FAST detection, one workgroup per cell (detect_fast.comp). k = 1 picks the best corner by
/// an atomic max unless `force_bitonic`; k > 1 always sorts. A cell is kept in shared memory at
/// 8 B a pixel, or packed at 2 B a pixel where that does not fit the device or `force_packed`
/// (tests); cells that fit neither are an Error naming the largest cell size that fits.
class FastDetectPass {
 public:
  FastDetectPass(const gpu::Context& context, int cell_px, int points_per_cell, uint32_t workgroup_size,
                 bool force_bitonic = false, bool force_packed = false);

  /// Bindings: atlas (uint16), occupancy (uint per cell), masks (vec4 x, y, w, h), detection slots.
  [[nodiscard]] gpu::DescriptorSet make_set(const gpu::Buffer& atlas, const gpu::Buffer& occupancy,
                                            const gpu::Buffer& masks, const gpu::Buffer& detections) const;
  /// Dispatches one workgroup per cell of `params.num_cells` and camera: `num_cameras` cameras of
  /// equal size whose offsets step by params.camera_*_step.
  void record(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& set, const DetectParams& params,
              uint32_t num_cameras = 1) const;
  [[nodiscard]] int points_per_cell() const { return points_per_cell_; }
  /// Whether the cells are kept packed (8-bit pixels and scores) in shared memory.
  [[nodiscard]] bool packed() const { return packed_; }

 private:
  const gpu::Context* context_;
  int points_per_cell_;
  gpu::ComputePipeline pipeline_;
  bool packed_ = false;
};

}  // namespace vkvio::frontend::vulkan
