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

HostSteps host_steps(const GpuStageTimes& t, double frame_ms) {
  return {{{"checks", t.host_checks_ms},
           {"images", t.host_images_ms},
           {"track_inputs", t.host_track_inputs_ms},
           {"seeds", t.host_seeds_ms},
           {"record", t.host_record_ms},
           {"submit", t.host_submit_ms},
           {"wait", t.host_wait_ms},
           {"read", t.host_read_ms},
           {"filter", t.host_filter_ms},
           {"timestamps", t.host_timestamps_ms},
           {"output", t.host_output_ms},
           {"without_wait", frame_ms - t.host_wait_ms},
           {"gpu", t.total_ms}}};
}

void HostStepTotals::add(const GpuStageTimes& times, double frame_ms) {
  const HostSteps steps = host_steps(times, frame_ms);
  for (std::size_t i = 0; i < steps.size(); ++i) sums_ms_[i] += steps[i].second;
  ++frames_;
}

std::vector<std::pair<std::string, double>> HostStepTotals::means_ms() const {
  std::vector<std::pair<std::string, double>> means;
  if (frames_ == 0) return means;
  const HostSteps names = host_steps({}, 0);
  for (std::size_t i = 0; i < names.size(); ++i) {
    means.emplace_back(names[i].first, sums_ms_[i] / static_cast<double>(frames_));
  }
  return means;
}

void add_to_stage_times(const GpuStageTimes& gpu_times, FrontendStageTimes& times) {
  times.pyramid_ms = gpu_times.upload_ms + gpu_times.pyramid_ms;
  times.tracking_ms = gpu_times.tracking_ms;
  times.detection_ms = gpu_times.detection_ms;
  times.matching_ms = gpu_times.matching_ms + gpu_times.readback_ms;
}

}  // namespace vkvio::frontend::vulkan
