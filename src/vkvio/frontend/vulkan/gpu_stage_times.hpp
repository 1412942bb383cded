// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan frontend's GPU stage times: where each frame writes its timestamps, and the times read
// from them after the frame's fence.
#pragma once

#include <cstdint>

#include "vkvio/frontend/frontend.hpp"
#include "vkvio/gpu/timestamp_queries.hpp"

namespace vkvio::frontend::vulkan {

/// GPU stage times of the last frame (timestamps), milliseconds.
struct GpuStageTimes {
  double upload_ms = 0;  ///< image and occupancy copies
  double pyramid_ms = 0;
  double tracking_ms = 0;
  double detection_ms = 0;  ///< cam0 plus non-overlap detection
  double matching_ms = 0;
  double readback_ms = 0;  ///< result copy into host memory
  double total_ms = 0;     ///< first to last timestamp
  // Host side of the same frame (steady clock), to see where the wall time goes.
  double host_inputs_ms = 0;       ///< image memcpy + track inputs + occupancy seeds
  double host_record_ms = 0;       ///< command buffer recording
  double host_submit_wait_ms = 0;  ///< submit + fence wait (includes the GPU time)
  double host_results_ms = 0;      ///< reading results, ids, epipolar check
  // The frame's command buffers (both of a split frame): the chain of dependent work it pays for.
  uint32_t dispatches = 0;
  uint32_t barriers = 0;
};

/// Timestamp slots of one frame, in recording order.
enum Stamp : uint32_t { kStart, kUploaded, kPyramids, kTracked, kDetected, kMatched, kDetectedOthers, kEnd, kStamps };

/// Fetches the frame's timestamps (after its fence) into the GPU fields of `times` (host fields kept).
void read_gpu_stage_times(gpu::TimestampQueries& timestamps, GpuStageTimes& times);

/// The frontend-neutral stage times of a frame from its GPU ones: the upload counts as pyramid,
/// the readback as matching.
void add_to_stage_times(const GpuStageTimes& gpu_times, FrontendStageTimes& times);

}  // namespace vkvio::frontend::vulkan
