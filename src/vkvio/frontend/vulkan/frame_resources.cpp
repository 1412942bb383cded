// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/frame_resources.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <optional>

#include "vkvio/frontend/patch_pattern.hpp"
#include "vkvio/frontend/vulkan/gpu_stage_times.hpp"

namespace vkvio::frontend::vulkan {

FrameResources::Recording FrameResources::make_recording(const gpu::Context& context, const VulkanTuning& tuning) {
  Recording recording;
  recording.recorder = std::make_unique<gpu::CommandRecorder>(context);
  recording.recorder->set_spin_wait(
      std::chrono::nanoseconds(static_cast<int64_t>(std::max(0.0, tuning.spin_wait_ms) * 1e6)));
  recording.timestamps = std::make_unique<gpu::TimestampQueries>(context, kStamps);
  return recording;
}

FrameResources::FrameResources(const gpu::Context& context, const FrameLayout& l, const FrontendConfig& config,
                               TrackReduction reduction, const VulkanTuning& tuning)
    : atlas(context, 2 * l.atlas.total_bytes(), gpu::MemoryDomain::DeviceLocal, "pyramid atlas"),
      // Also the source of the tracking dispatches' workgroup counts (written by the host each frame).
      upload(context, l.upload_bytes, gpu::MemoryDomain::Upload, "frame upload",
             gpu::Buffer::kDefaultUsage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT),
      occupancy(context, l.occupancy_bytes(), gpu::MemoryDomain::DeviceLocal, "cell occupancy"),
      // Constant for the whole run and a few dozen bytes: read by the GPU straight from host memory.
      masks(context, std::max<std::size_t>(16, l.mask_rects.size() * sizeof(float)), gpu::MemoryDomain::Upload,
            "mask rects"),
      results(context, l.results_bytes, gpu::MemoryDomain::DeviceLocal, "frame results"),
      readback(context, l.results_bytes, gpu::MemoryDomain::Readback, "frame readback") {
  if (!l.mask_rects.empty())
    std::memcpy(masks.mapped().data(), l.mask_rects.data(), l.mask_rects.size() * sizeof(float));
  const uint32_t subgroup = std::max<uint32_t>(1, context.info().subgroup_size);
  const bool cpu_device = context.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  std::optional<FusedPyramidShape> fused_tile;
  if (tuning.fused_tile_width != 0 && tuning.fused_tile_height != 0) {
    fused_tile = FusedPyramidShape{tuning.fused_tile_width, tuning.fused_tile_height, 0, 0};
  }
  pyramid = std::make_unique<PyramidPass>(context, subgroup, 8, tuning.pyramid, fused_tile);
  detect = std::make_unique<FastDetectPass>(context, config.detection_grid_size_px, config.detection_num_points_cell,
                                            cpu_device ? 64u : 256u);
  track = std::make_unique<KltTrackPass>(context, *find_patch_pattern(config.patch_pattern), reduction);
  pyramid_bindings = pyramid->make_bindings(atlas, l.atlas, {0, l.atlas_half_elements}, &upload, &occupancy);
  detect_set = detect->make_set(atlas, occupancy, masks, results);
  detect_host_set = detect->make_set(atlas, occupancy, masks, readback);
  // Tracks and matches are read by no later pass: written straight into host memory (no copy).
  track_set = track->make_set(atlas, upload, results, tuning.results_to_host ? readback : results, occupancy, masks,
                              gpu::BufferBinding(upload, l.upload_jobs, l.jobs_bytes()), readback);
  one_time = make_recording(context, tuning);
}

}  // namespace vkvio::frontend::vulkan
