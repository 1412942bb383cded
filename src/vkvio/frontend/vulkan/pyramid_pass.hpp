// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "vkvio/frontend/vulkan/pyramid_atlas.hpp"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/compute_pipeline.hpp"
#include "vkvio/gpu/context.hpp"

namespace vkvio::frontend::vulkan {

/// Builds levels 1.. of every camera's pyramid in an atlas whose level 0 is already written: one
/// dispatch per level and camera, a barrier between levels (each level reads the previous one).
class PyramidPass {
 public:
  PyramidPass(const gpu::Context& context, uint32_t tile_width, uint32_t tile_height);

  /// The descriptor set binding `atlas` for record(); make one per atlas at start-up.
  [[nodiscard]] gpu::DescriptorSet make_set(const gpu::Buffer& atlas) const;
  /// Records the level dispatches (assumes level 0 is visible to compute) ending with a compute
  /// barrier. `base_offset` (elements) is added to every layout offset: where this atlas starts.
  void record(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& atlas_set, const PyramidAtlas& layout,
              uint32_t base_offset = 0) const;

 private:
  const gpu::Context* context_;
  uint32_t tile_width_;
  uint32_t tile_height_;
  gpu::ComputePipeline pipeline_;
};

}  // namespace vkvio::frontend::vulkan
