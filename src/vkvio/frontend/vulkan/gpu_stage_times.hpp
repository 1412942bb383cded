// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan frontend's GPU stage times: where each frame writes its timestamps, and the times read
// from them after the frame's fence.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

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
  double host_inputs_ms = 0;       ///< images + track inputs + occupancy seeds (the three below)
  double host_record_ms = 0;       ///< tracking jobs + command buffer recording (reused: looked up)
  double host_submit_wait_ms = 0;  ///< submit + fence wait (includes the GPU time)
  double host_results_ms = 0;      ///< reading results, ids, epipolar check, duplicate tracks
  // The same, finer: every host step of process() / process_in_place(), summing to the frame's wall time
  // but for the clock reads between them.
  double host_checks_ms = 0;        ///< the frame contract's checks (process() only)
  double host_images_ms = 0;        ///< images into upload memory (narrowed or copied; in place: widened if needed)
  double host_track_inputs_ms = 0;  ///< previous keypoints with the backend's predicted positions
  double host_seeds_ms = 0;         ///< occupancy seeds (the non-overlap cells cam0 covers)
  double host_submit_ms = 0;        ///< vkQueueSubmit
  double host_wait_ms = 0;          ///< fence wait: the GPU's time, the host's wake-up (split frame: both submits)
  double host_read_ms = 0;          ///< tracks kept, ids, matches, non-overlap detections
  double host_filter_ms = 0;        ///< epipolar check and duplicate tracks of cameras >= 1
  double host_timestamps_ms = 0;    ///< GPU timestamps fetched and turned into stage times
  double host_output_ms = 0;        ///< the frame's keypoints copied into the result

  // The frame's command buffers (both of a split frame): the chain of dependent work it pays for.
  uint32_t dispatches = 0;
  uint32_t barriers = 0;
};

/// Every host step of a frame by name (GpuStageTimes::host_*_ms without "host_" and "_ms"), then
/// "without_wait": `frame_ms` (the frame's wall time) less the fence wait, the host's own work, and
/// "gpu": the GPU's own time (timestamps, first to last; part of the wait, not a step of its own).
using HostSteps = std::array<std::pair<const char*, double>, 13>;
[[nodiscard]] HostSteps host_steps(const GpuStageTimes& times, double frame_ms);

/// The host steps summed over frames, for the mean of each over a whole run (a pipeline's FE).
class HostStepTotals {
 public:
  void add(const GpuStageTimes& times, double frame_ms);
  /// Per step (host_steps' order), its mean over the frames added; empty before the first.
  [[nodiscard]] std::vector<std::pair<std::string, double>> means_ms() const;

 private:
  std::array<double, std::tuple_size_v<HostSteps>> sums_ms_{};
  std::size_t frames_ = 0;
};

/// Timestamp slots of one frame, in recording order.
enum Stamp : uint32_t { kStart, kUploaded, kPyramids, kTracked, kDetected, kMatched, kDetectedOthers, kEnd, kStamps };

/// Fetches the frame's timestamps (after its fence) into the GPU fields of `times` (host fields kept).
void read_gpu_stage_times(gpu::TimestampQueries& timestamps, GpuStageTimes& times);

/// The frontend-neutral stage times of a frame from its GPU ones: the upload counts as pyramid,
/// the readback as matching.
void add_to_stage_times(const GpuStageTimes& gpu_times, FrontendStageTimes& times);

}  // namespace vkvio::frontend::vulkan
