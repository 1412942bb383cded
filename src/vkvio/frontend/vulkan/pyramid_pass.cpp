// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/pyramid_pass.hpp"

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/vulkan/shaders.hpp"
#include "vkvio/frontend/vulkan/shaders/include/pass_params.h"

namespace vkvio::frontend::vulkan {

static_assert(sizeof(PyramidParams) == 24, "must match PyramidParams in pass_params.h as seen by GLSL");

PyramidPass::PyramidPass(const gpu::Context& context, uint32_t tile_width, uint32_t tile_height)
    : context_(&context),
      tile_width_(tile_width),
      tile_height_(tile_height),
      pipeline_(context, {shaders::downsample_pyramid(), 1, sizeof(PyramidParams), {tile_width, tile_height}}) {
  const uint64_t shared_bytes = uint64_t{4} * (2 * tile_height + 3) * tile_width;
  if (tile_width * tile_height > context.info().max_workgroup_invocations ||
      shared_bytes > context.info().shared_memory_bytes) {
    throw Error(fmt::format("GPU '{}' lacks room for a {}x{} pyramid tile ({} invocations, {} B shared memory)",
                            context.info().name, tile_width, tile_height, context.info().max_workgroup_invocations,
                            context.info().shared_memory_bytes));
  }
}

gpu::DescriptorSet PyramidPass::make_set(const gpu::Buffer& atlas) const {
  return gpu::DescriptorSet(*context_, pipeline_, {atlas});
}

void PyramidPass::record(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& atlas_set,
                         const PyramidAtlas& layout, uint32_t base_offset) const {
  for (int level = 1; level < layout.num_levels(); ++level) {
    for (int camera = 0; camera < layout.num_cameras(); ++camera) {
      PyramidParams params{};
      params.src_offset = base_offset + layout.level_offset(camera, level - 1);
      params.src_width = static_cast<uint32_t>(layout.width(camera, level - 1));
      params.src_height = static_cast<uint32_t>(layout.height(camera, level - 1));
      params.dst_offset = base_offset + layout.level_offset(camera, level);
      params.dst_width = static_cast<uint32_t>(layout.width(camera, level));
      params.dst_height = static_cast<uint32_t>(layout.height(camera, level));
      recorder.dispatch(pipeline_, atlas_set, params, (params.dst_width + tile_width_ - 1) / tile_width_,
                        (params.dst_height + tile_height_ - 1) / tile_height_);
    }
    recorder.compute_barrier();
  }
}

}  // namespace vkvio::frontend::vulkan
