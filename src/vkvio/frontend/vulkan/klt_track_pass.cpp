// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"

#include <cstring>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/vulkan/shaders.hpp"

namespace vkvio::frontend::vulkan {

static_assert(sizeof(TrackParams) == 88, "must match TrackParams in pass_params.h as seen by GLSL");

TrackReduction choose_track_reduction(const gpu::DeviceInfo& info, VulkanVariant requested) {
  switch (requested) {
    case VulkanVariant::Shared:
      return TrackReduction::SharedMemory;
    case VulkanVariant::Subgroup:
      if (!info.has_subgroup_arithmetic()) {
        throw Error(fmt::format("--vulkan-variant subgroup: GPU '{}' lacks subgroup arithmetic in compute shaders "
                                "(use 'shared' or 'auto')",
                                info.name));
      }
      return TrackReduction::Subgroup;
    case VulkanVariant::Auto:
      break;
  }
  return info.has_subgroup_arithmetic() ? TrackReduction::Subgroup : TrackReduction::SharedMemory;
}

namespace {

gpu::Buffer upload_pattern(const gpu::Context& context, const PatchPattern& pattern) {
  // The pattern is read by every workgroup: it lives in device-local memory, uploaded once here.
  const std::size_t bytes = static_cast<std::size_t>(pattern.num_points) * 2 * sizeof(float);
  gpu::Buffer staging(context, bytes, gpu::MemoryDomain::Upload, "pattern staging");
  auto* out = staging.mapped_as<float>().data();
  for (int i = 0; i < pattern.num_points; ++i) {
    out[2 * i] = pattern.offsets_px[static_cast<std::size_t>(i)].x;
    out[2 * i + 1] = pattern.offsets_px[static_cast<std::size_t>(i)].y;
  }
  gpu::Buffer device(context, bytes, gpu::MemoryDomain::DeviceLocal, "pattern");
  gpu::CommandRecorder recorder(context);
  recorder.begin();
  recorder.copy(staging, device, bytes);
  recorder.transfer_to_compute_barrier();
  recorder.end();
  recorder.submit_and_wait();
  return device;
}

}  // namespace

KltTrackPass::KltTrackPass(const gpu::Context& context, const PatchPattern& pattern, TrackReduction reduction)
    : context_(&context),
      reduction_(reduction),
      // One subgroup per point: the workgroup is exactly one subgroup wide (also for the shared
      // variant, which then needs no subgroup operation at all).
      lanes_(std::max<uint32_t>(1, context.info().subgroup_size)),
      pattern_(upload_pattern(context, pattern)) {
  VKVIO_ENSURE(pattern.num_points > 0 && pattern.num_points <= static_cast<int>(kMaxPatternPoints),
               "pattern {} has {} points", pattern.id, pattern.num_points);
  const auto points = static_cast<uint32_t>(pattern.num_points);
  pipeline_ = gpu::ComputePipeline(
      context, {reduction == TrackReduction::Subgroup ? shaders::track_patches_subgroup() : shaders::track_patches_shared(),
                7, sizeof(TrackParams), {lanes_, points, (points + lanes_ - 1) / lanes_}});
}

gpu::DescriptorSet KltTrackPass::make_set(const gpu::Buffer& atlas, const gpu::Buffer& inputs,
                                          const gpu::Buffer& detections, const gpu::Buffer& outputs,
                                          const gpu::Buffer& occupancy, const gpu::Buffer& masks) const {
  return gpu::DescriptorSet(*context_, pipeline_, {atlas, pattern_, inputs, detections, outputs, occupancy, masks});
}

void KltTrackPass::record(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& set,
                          const TrackParams& params) const {
  recorder.dispatch(pipeline_, set, params, params.num_points);
}

}  // namespace vkvio::frontend::vulkan
