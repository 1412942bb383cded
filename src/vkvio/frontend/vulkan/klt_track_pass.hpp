// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/patch_pattern.hpp"
#include "vkvio/frontend/vulkan/shaders/include/pass_params.h"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/compute_pipeline.hpp"
#include "vkvio/gpu/context.hpp"

namespace vkvio::frontend::vulkan {

/// How the tracking kernel combines its per-invocation partial sums.
enum class TrackReduction { Subgroup, SharedMemory };

/// The tracking variant for a device and a config: `Auto` takes subgroup arithmetic when the device
/// has it in compute shaders; forcing `Subgroup` on a device without it is a clear error.
TrackReduction choose_track_reduction(const gpu::DeviceInfo& info, VulkanVariant requested);

/// One tracked point as the shader reads it: reference position and initial guess, level-0 pixels.
struct TrackInput {
  float ref_x, ref_y, guess_x, guess_y;
};
/// One result: the forward position and 1 when accepted by every check (0 otherwise).
struct TrackOutput {
  float x, y, accepted, unused;
};
static_assert(sizeof(TrackInput) == 16 && sizeof(TrackOutput) == 16, "match vec4 in track_patches.comp");

/// KLT tracking with forward-backward check, one workgroup (one subgroup) per point
/// (track_patches.comp). The same pass tracks temporally and matches across cameras.
class KltTrackPass {
 public:
  KltTrackPass(const gpu::Context& context, const PatchPattern& pattern, TrackReduction reduction);

  /// Bindings: atlas, inputs (TrackInput), detection slots, outputs (TrackOutput), occupancy,
  /// mask rects (vec4 x, y, w, h), jobs (TrackParams), where jobs with copy_slots copy the
  /// detection slots they read (uvec2, same index as in `detections`).
  [[nodiscard]] gpu::DescriptorSet make_set(const gpu::Buffer& atlas, const gpu::Buffer& inputs,
                                            const gpu::Buffer& detections, const gpu::Buffer& outputs,
                                            const gpu::Buffer& occupancy, const gpu::Buffer& masks,
                                            gpu::BufferBinding jobs, const gpu::Buffer& slot_copy) const;
  /// One dispatch of `num_groups` workgroups running jobs [first_job, first_job + num_jobs) (each
  /// job's first_group and num_points say which workgroups are its points).
  void record(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& set, uint32_t first_job, uint32_t num_jobs,
              uint32_t num_groups) const;
  /// The same with the workgroup count read at execution from `arguments` (VkDispatchIndirectCommand),
  /// so that a pre-recorded command buffer serves frames with any number of points.
  void record_indirect(gpu::CommandRecorder& recorder, const gpu::DescriptorSet& set, uint32_t first_job,
                       uint32_t num_jobs, const gpu::Buffer& arguments, uint64_t arguments_offset) const;
  [[nodiscard]] TrackReduction reduction() const { return reduction_; }
  [[nodiscard]] uint32_t lanes() const { return lanes_; }

 private:
  const gpu::Context* context_;
  TrackReduction reduction_;
  uint32_t lanes_;
  gpu::Buffer pattern_;
  gpu::ComputePipeline pipeline_;
};

}  // namespace vkvio::frontend::vulkan
