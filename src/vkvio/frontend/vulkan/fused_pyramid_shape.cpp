// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/fused_pyramid_shape.hpp"

#include <algorithm>

namespace vkvio::frontend::vulkan {
namespace {

// The range of the level `levels_finer` below the coarsest that a tile of n pixels needs at most:
// each level finer doubles it and adds the 5-tap footprint's 3 (2 n + 3).
uint64_t range_px(uint32_t n, int levels_finer) {
  const uint64_t scale = uint64_t{1} << levels_finer;
  return scale * n + 3 * (scale - 1);
}

}  // namespace

uint64_t FusedPyramidShape::shared_bytes_for(uint32_t tile_width, uint32_t tile_height, int reductions) {
  const uint64_t cols0 = range_px(tile_width, reductions), rows0 = range_px(tile_height, reductions);
  const uint64_t cols1 = range_px(tile_width, reductions - 1), rows1 = range_px(tile_height, reductions - 1);
  const uint64_t cols2 = reductions >= 2 ? range_px(tile_width, reductions - 2) : 0;
  const uint64_t packed_level0 = rows0 * ((cols0 + 1) / 2 + 1);  // two pixels a word, +1 for odd starts
  const uint64_t level1_sums = rows0 * cols1;                    // written over it
  const uint64_t later = cols1 * rows1 + rows1 * cols2;          // a level and the next one's sums
  return 4 * std::max({packed_level0, level1_sums, later});
}

double FusedPyramidShape::level0_read_factor(uint32_t tile_width, uint32_t tile_height, int reductions) {
  const double owned = static_cast<double>(uint64_t{tile_width} << reductions) *
                       static_cast<double>(uint64_t{tile_height} << reductions);
  return static_cast<double>(range_px(tile_width, reductions) * range_px(tile_height, reductions)) / owned;
}

std::optional<FusedPyramidShape> FusedPyramidShape::choose(const gpu::DeviceInfo& device, int reductions) {
  if (reductions < 1 || reductions > 7) return std::nullopt;
  // 256 invocations loop over a few thousand pixels per level on a GPU; lavapipe runs a workgroup's
  // invocations on one core in SIMD batches, where fewer keep the loops short.
  const uint32_t wanted = device.type == VK_PHYSICAL_DEVICE_TYPE_CPU ? 128u : 256u;
  const uint32_t invocations = std::min({wanted, device.max_workgroup_invocations, device.max_workgroup_size[0]});
  if (invocations == 0) return std::nullopt;
  // At most 16 x 16: larger tiles (where a GPU offers more than 48 KiB) would leave EuRoC's
  // 94 x 60 coarsest level a dozen workgroups, too few to spread over the GPU.
  std::optional<FusedPyramidShape> best;
  for (const uint32_t w : {1u, 2u, 4u, 8u, 16u}) {
    for (const uint32_t h : {1u, 2u, 4u, 8u, 16u}) {
      const uint64_t bytes = shared_bytes_for(w, h, reductions);
      if (bytes > device.shared_memory_bytes) continue;
      const double factor = level0_read_factor(w, h, reductions);
      const bool better = !best || factor < level0_read_factor(best->tile_width, best->tile_height, reductions) ||
                          (factor == level0_read_factor(best->tile_width, best->tile_height, reductions) && w > h);
      if (better) best = FusedPyramidShape{w, h, invocations, bytes};
    }
  }
  return best;
}

}  // namespace vkvio::frontend::vulkan
