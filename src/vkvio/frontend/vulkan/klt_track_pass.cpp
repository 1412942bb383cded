// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"

#include <cstring>
#include <span>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/vulkan/shaders.hpp"

namespace vkvio::frontend::vulkan {

static_assert(sizeof(TrackParams) == 96 && sizeof(TrackPush) == 8,
              "must match TrackParams in pass_params.h as seen by GLSL");

TrackReduction choose_track_reduction(const gpu::DeviceInfo& info, VulkanVariant requested) {
  switch (requested) {
    case VulkanVariant::Shared: return TrackReduction::SharedMemory;
    case VulkanVariant::Subgroup:
      if (!info.has_subgroup_arithmetic()) {
        throw Error(
            fmt::format("--vulkan-variant subgroup: GPU '{}' lacks subgroup arithmetic in compute shaders "
                        "(use 'shared' or 'auto')",
                        info.name));
      }
      return TrackReduction::Subgroup;
    case VulkanVariant::Auto: break;
  }
  return info.has_subgroup_arithmetic() ? TrackReduction::Subgroup : TrackReduction::SharedMemory;
}

namespace {

gpu::Buffer upload_pattern(const gpu::Context& context, const PatchPattern& pattern) {
  // The pattern is read by every workgroup: it lives in device-local memory, uploaded once here.
  std::vector<float> offsets;
  for (int i = 0; i < pattern.num_points; ++i) {
    offsets.push_back(pattern.offsets_px[static_cast<std::size_t>(i)].x);
    offsets.push_back(pattern.offsets_px[static_cast<std::size_t>(i)].y);
  }
  return gpu::make_device_buffer(context, std::as_bytes(std::span<const float>(offsets)), "pattern");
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
  pipeline_ = gpu::ComputePipeline(context, {reduction == TrackReduction::Subgroup ? shaders::track_patches_subgroup()
                                                                                   : shaders::track_patches_shared(),
                                             9,
                                             sizeof(TrackPush),
                                             {lanes_, points, (points + lanes_ - 1) / lanes_}});
}

gpu::DescriptorSet KltTrackPass::make_set(const gpu::Buffer& atlas, const gpu::Buffer& inputs,
                                          const gpu::Buffer& detections, const gpu::Buffer& outputs,
                                          const gpu::Buffer& occupancy, const gpu::Buffer& masks,
                                          gpu::BufferBinding jobs, const gpu::Buffer& slot_copy) const {
  return gpu::DescriptorSet(*context_, pipeline_,
                            {atlas, pattern_, inputs, detections, outputs, occupancy, masks, jobs, slot_copy});
}

void KltTrackPass::record(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& set, uint32_t first_job,
                          uint32_t num_jobs, uint32_t num_groups) const {
  recorder.dispatch(pipeline_, set, TrackPush{first_job, num_jobs}, num_groups);
}

void KltTrackPass::record_indirect(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& set, uint32_t first_job,
                                   uint32_t num_jobs, const gpu::Buffer& arguments, uint64_t arguments_offset) const {
  recorder.dispatch_indirect(pipeline_, set, TrackPush{first_job, num_jobs}, arguments, arguments_offset);
}

}  // namespace vkvio::frontend::vulkan
