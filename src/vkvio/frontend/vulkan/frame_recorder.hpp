// SPDX-License-Identifier: BSD-3-Clause
// Records a Vulkan frontend frame into a command buffer, one function per stage: upload copy →
// pyramids → temporal tracking → cam0 detection → matching → non-overlap detection → result copy,
// with the barriers between them and the GpuStageTimes timestamps.
#pragma once

#include <cstdint>
#include <vector>

#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/vulkan/frame_layout.hpp"
#include "vkvio/frontend/vulkan/frame_resources.hpp"
#include "vkvio/frontend/vulkan/frame_state.hpp"
#include "vkvio/frontend/vulkan/gpu_stage_times.hpp"
#include "vkvio/frontend/vulkan/vulkan_tuning.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/timestamp_queries.hpp"

namespace vkvio::frontend::vulkan {

class FrameRecorder {
 public:
  FrameRecorder(const FrameLayout& layout, FrameResources& resources, const FrontendConfig& config,
                const VulkanTuning& tuning);

  /// Records `part` of the frame `state` describes. A Reusable recording serves every frame of its
  /// kind (format, has_previous, parity): its workgroup counts come from the indirect buffer.
  void record(RecordPart part, const FrameState& state, gpu::CommandRecorder& recorder,
              gpu::TimestampQueries& timestamps, gpu::CommandRecorder::Usage usage) const;

  /// Whether a frame of `format` has level 1 read level 0 from the upload buffer.
  [[nodiscard]] bool level0_from_upload(InputFormat format) const;
  /// Whether cam0's detection writes its slots straight into readback memory (results_to_host).
  [[nodiscard]] bool cam0_slots_to_host(RecordPart part) const;
  /// Whether a frame's `part` detects in the other cameras beside cam0, before the matching.
  [[nodiscard]] bool others_detected_first(RecordPart part) const;

 private:
  /// What every stage of one recording needs.
  struct Frame {
    RecordPart part;
    const FrameState& state;
    gpu::CommandRecorder& rec;
    gpu::TimestampQueries& timestamps;
    bool indirect;  ///< reusable: point counts from the indirect buffer
  };
  void stamp(const Frame& f, Stamp which) const;
  void record_upload_copy(const Frame& f) const;
  void record_pyramids(const Frame& f) const;
  void record_temporal_tracking(const Frame& f) const;
  void record_cam0_detection(const Frame& f) const;
  /// The end of an UntilDetection part: cam0's slots to the host.
  void record_cam0_readback(const Frame& f) const;
  /// Whether anything was recorded (no barrier after it: the caller adds one where a pass reads it).
  bool record_matching(const Frame& f) const;
  void record_nonoverlap_detection(const Frame& f) const;
  /// Without results_to_host: what the host reads, copied into readback memory.
  void record_result_copy(const Frame& f) const;
  void record_tracking(gpu::CommandRecorder& recorder, uint32_t first_job, uint32_t num_jobs, uint32_t total_groups,
                       const std::vector<uint32_t>& groups_per_job) const;

  const FrameLayout* layout_;
  FrameResources* resources_;
  const FrontendConfig* config_;
  const VulkanTuning* tuning_;
};

}  // namespace vkvio::frontend::vulkan
