// SPDX-License-Identifier: BSD-3-Clause
// Every GPU object of the Vulkan frontend that is made once for the sequence's image sizes (from a
// FrameLayout): the buffers, the passes and their descriptor sets, and the command buffers with
// their timestamp pools. Nothing here changes from frame to frame (that is FrameState).
#pragma once

#include <array>
#include <cstddef>
#include <memory>

#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/vulkan/fast_detect_pass.hpp"
#include "vkvio/frontend/vulkan/frame_layout.hpp"
#include "vkvio/frontend/vulkan/klt_track_pass.hpp"
#include "vkvio/frontend/vulkan/pyramid_pass.hpp"
#include "vkvio/frontend/vulkan/vulkan_tuning.hpp"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/timestamp_queries.hpp"

namespace vkvio::frontend::vulkan {

struct FrameResources {
  FrameResources(const gpu::Context& context, const FrameLayout& layout, const FrontendConfig& config,
                 TrackReduction reduction, const VulkanTuning& tuning);

  /// A command buffer with the timestamp pool its frames write.
  struct Recording {
    std::unique_ptr<gpu::CommandRecorder> recorder;
    std::unique_ptr<gpu::TimestampQueries> timestamps;
  };
  /// Index of the frame kind's reusable recording in `prerecorded`.
  /// A recorder (polling its fence per `tuning`) and a pool of GpuStageTimes' timestamps.
  [[nodiscard]] static Recording make_recording(const gpu::Context& context, const VulkanTuning& tuning);
  [[nodiscard]] static std::size_t prerecorded_slot(InputFormat format, bool has_previous, int parity) {
    return static_cast<std::size_t>((format == InputFormat::Gray8 ? 4 : 0) + (has_previous ? 2 : 0) + parity);
  }

  /// Two frames' pyramids; level 0 + occupancy seeds + track inputs + jobs + workgroup counts
  /// (written by the host each frame); cell occupancy; mask rects; results on the device and in
  /// host-cached memory.
  gpu::Buffer atlas, upload, occupancy, masks, results, readback;
  std::unique_ptr<PyramidPass> pyramid;
  std::unique_ptr<FastDetectPass> detect;
  std::unique_ptr<KltTrackPass> track;
  PyramidPass::Bindings pyramid_bindings;
  gpu::DescriptorSet detect_set, detect_host_set, track_set;  ///< detect_host_set: slots → readback
  Recording one_time;                                         ///< frames recorded anew (and the split frames)
  /// Frames recorded once and reused: [8-bit input · 4 + has previous frame · 2 + parity].
  std::array<Recording, 8> prerecorded;
};

}  // namespace vkvio::frontend::vulkan
