// SPDX-License-Identifier: BSD-3-Clause
// The workgroup shape of the fused pyramid dispatch (shaders/fused_pyramid.comp), picked from the
// device's limits: no GPU needed, so unit-testable.
#pragma once

#include <cstdint>
#include <optional>

#include "vkvio/gpu/device_info.hpp"

namespace vkvio::frontend::vulkan {

/// One workgroup of the fused dispatch owns a tile_width × tile_height tile of the coarsest level
/// and builds, in shared memory, the ranges of every finer level that tile needs (with halos).
struct FusedPyramidShape {
  uint32_t tile_width = 0;  ///< pixels of the coarsest level
  uint32_t tile_height = 0;
  uint32_t invocations = 0;  ///< of the workgroup (one dimension)
  uint64_t shared_bytes = 0;

  /// Shared memory of a workgroup for `reductions` levels (what fused_pyramid.comp declares): the
  /// largest of the packed level-0 range (2 pixels a word), level 1's horizontal sums over its rows
  /// (written over it) and a level-1 range with level 2's sums.
  [[nodiscard]] static uint64_t shared_bytes_for(uint32_t tile_width, uint32_t tile_height, int reductions);
  /// Level-0 pixels the workgroup reads per level-0 pixel it owns (interior tiles): the halo's cost.
  [[nodiscard]] static double level0_read_factor(uint32_t tile_width, uint32_t tile_height, int reductions);

  /// The tile of at most 16 × 16 with the smallest level0_read_factor (wider first) whose shared memory fits
  /// `device`; none when even 1 × 1 does not (many levels) or `reductions` is outside 1..7.
  [[nodiscard]] static std::optional<FusedPyramidShape> choose(const gpu::DeviceInfo& device, int reductions);
};

}  // namespace vkvio::frontend::vulkan
