// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/vulkan/gpu_stage_times.hpp"

namespace vkvio::frontend::vulkan {

void read_gpu_stage_times(gpu::TimestampQueries& ts, GpuStageTimes& times) {
  ts.fetch();
  times.upload_ms = ts.elapsed_ms(kStart, kUploaded);
  times.pyramid_ms = ts.elapsed_ms(kUploaded, kPyramids);
  times.tracking_ms = ts.elapsed_ms(kPyramids, kTracked);
  times.detection_ms = ts.elapsed_ms(kTracked, kDetected) + ts.elapsed_ms(kMatched, kDetectedOthers);
  times.matching_ms = ts.elapsed_ms(kDetected, kMatched);
  times.readback_ms = ts.elapsed_ms(kDetectedOthers, kEnd);
  times.total_ms = ts.elapsed_ms(kStart, kEnd);
}

void add_to_stage_times(const GpuStageTimes& gpu_times, FrontendStageTimes& times) {
  times.pyramid_ms = gpu_times.upload_ms + gpu_times.pyramid_ms;
  times.tracking_ms = gpu_times.tracking_ms;
  times.detection_ms = gpu_times.detection_ms;
  times.matching_ms = gpu_times.matching_ms + gpu_times.readback_ms;
}

}  // namespace vkvio::frontend::vulkan
