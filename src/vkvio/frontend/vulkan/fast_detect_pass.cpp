// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"

#include <algorithm>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/vulkan/shaders.hpp"

namespace vkvio::frontend::vulkan {

static_assert(sizeof(DetectParams) == 72, "must match DetectParams in pass_params.h as seen by GLSL");

namespace {

// Strict 3×3 maxima are never 8-neighbours, so an n×n interior holds at most ⌈n/2⌉² of them.
uint32_t candidate_capacity(int cell_px) {
  const int interior = std::max(cell_px - 6, 1);
  const auto most = static_cast<uint32_t>(((interior + 1) / 2) * ((interior + 1) / 2));
  uint32_t capacity = 1;
  while (capacity < most) capacity <<= 1;
  return capacity;
}

// The shader's shared memory: the cell's tile and score map (one uint per pixel, or packed four
// pixels per uint), the candidate list, two counters.
uint64_t shared_bytes_for(int cell_px, bool packed) {
  const auto pixels = static_cast<uint64_t>(cell_px * cell_px);
  const uint64_t map_bytes = packed ? 4 * ((pixels + 3) / 4) : 4 * pixels;
  return 2 * map_bytes + 4 * uint64_t{candidate_capacity(cell_px)} + 8;
}

struct PipelineChoice {
  gpu::ComputePipeline pipeline;
  bool packed;
};

PipelineChoice make_pipeline(const gpu::Context& context, int cell_px, int points_per_cell, uint32_t workgroup_size,
                             bool force_bitonic, bool force_packed) {
  if (cell_px < 7 || cell_px > 255) {
    throw Error(
        fmt::format("config.optical_flow_detection_grid_size {} px is outside the Vulkan detector's range "
                    "7..255 (the CPU frontend has no upper bound: --frontend cpu)",
                    cell_px));
  }
  VKVIO_ENSURE(points_per_cell >= 1, "points per cell {}", points_per_cell);
  const uint32_t capacity = candidate_capacity(cell_px);
  const gpu::DeviceInfo& info = context.info();
  // The unpacked layout is the one checked on NVIDIA's driver (see detect_fast.comp): it stays
  // wherever it fits, and the packed one takes only the cells it does not.
  const bool packed = force_packed || shared_bytes_for(cell_px, false) > info.shared_memory_bytes;
  const uint64_t shared_bytes = shared_bytes_for(cell_px, packed);
  if (shared_bytes > info.shared_memory_bytes) {
    int fits = cell_px;
    while (fits > 8 && shared_bytes_for(fits, true) > info.shared_memory_bytes) --fits;
    throw Error(
        fmt::format("GPU '{}' lacks shared memory for {} px detection cells ({} B needed with 8-bit "
                    "pixels and scores, {} B available): config.optical_flow_detection_grid_size {} px "
                    "fits it; the CPU frontend needs no GPU: --frontend cpu",
                    info.name, cell_px, shared_bytes, info.shared_memory_bytes, fits));
  }
  workgroup_size = std::min(workgroup_size, info.max_workgroup_invocations);
  return {gpu::ComputePipeline(context,
                               {shaders::detect_fast(),
                                4,
                                sizeof(DetectParams),
                                {workgroup_size, static_cast<uint32_t>(cell_px), static_cast<uint32_t>(points_per_cell),
                                 force_bitonic ? 1u : 0u, capacity, packed ? 1u : 0u}}),
          packed};
}

}  // namespace

DetectParams grid_detect_params(const CellGrid& grid, int width, int height, const FrontendConfig& config) {
  DetectParams p{};
  p.width = static_cast<uint32_t>(width);
  p.height = static_cast<uint32_t>(height);
  p.x_start = static_cast<uint32_t>(grid.x_start);
  p.y_start = static_cast<uint32_t>(grid.y_start);
  p.rows = static_cast<uint32_t>(grid.rows);
  p.num_cells = static_cast<uint32_t>(grid.num_cells());
  p.min_threshold = static_cast<uint32_t>(
      fast_threshold_sequence(config.detection_max_threshold, config.detection_min_threshold).back());
  p.border_px = static_cast<uint32_t>(config.detection_border_px);
  p.safe_radius_px = config.image_safe_radius_px;
  return p;
}

FastDetectPass::FastDetectPass(const gpu::Context& context, int cell_px, int points_per_cell, uint32_t workgroup_size,
                               bool force_bitonic, bool force_packed)
    : context_(&context), points_per_cell_(points_per_cell) {
  PipelineChoice choice = make_pipeline(context, cell_px, points_per_cell, workgroup_size, force_bitonic, force_packed);
  pipeline_ = std::move(choice.pipeline);
  packed_ = choice.packed;
}

gpu::DescriptorSet FastDetectPass::make_set(const gpu::Buffer& atlas, const gpu::Buffer& occupancy,
                                            const gpu::Buffer& masks, const gpu::Buffer& detections) const {
  return gpu::DescriptorSet(*context_, pipeline_, {atlas, occupancy, masks, detections});
}

void FastDetectPass::record(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& set, const DetectParams& params,
                            uint32_t num_cameras) const {
  recorder.dispatch(pipeline_, set, params, params.num_cells, num_cameras);
}

}  // namespace vkvio::frontend::vulkan
