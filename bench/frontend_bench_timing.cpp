// SPDX-License-Identifier: BSD-3-Clause
#include "frontend_bench_timing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <thread>

#if VKVIO_WITH_VULKAN
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#endif

namespace vkvio::bench {

Stats stats_of(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double sq = 0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / static_cast<double>(v.size()));
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.min = v.front();
  s.max = v.back();
  return s;
}

nlohmann::json to_json(const Stats& s) {
  return {{"mean_ms", s.mean}, {"std_ms", s.std}, {"p50_ms", s.p50},
          {"p99_ms", s.p99},   {"min_ms", s.min}, {"max_ms", s.max}};
}

Timings time_frames(frontend::Frontend& fe, const std::vector<FrameSet>& frames, int warmup, bool gpu, bool in_place,
                    bool eight_bit, double pace_ms, bool as_pipeline) {
  Timings t;
  double points = 0;
  FrameObservations obs;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f > 0 && pace_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(pace_ms));
    const KeypointsPerCamera prediction = obs.cams;  // the previous frame's positions
    if (as_pipeline) {
      // A few cm of change per frame, as a moving rig's average landmark depth.
      fe.set_depth_guess_m(2.0 + 0.01 * static_cast<double>(f % 16));
    }
#if VKVIO_WITH_VULKAN
    if (in_place) {
      auto& vk = static_cast<frontend::vulkan::VulkanFrontend&>(fe);
      const auto write_start = std::chrono::steady_clock::now();
      if (eight_bit) {
        const std::vector<ImageView<uint8_t>> views = vk.input_images8();
        for (std::size_t cam = 0; cam < views.size(); ++cam) {
          const Image16& image = frames[f].images[cam];
          std::transform(image.data(), image.data() + image.size(), views[cam].data,  // stride = width
                         [](uint16_t v) { return static_cast<uint8_t>(v >> 8); });
        }
      } else {
        const std::vector<ImageView<uint16_t>> views = vk.input_images();
        for (std::size_t cam = 0; cam < views.size(); ++cam) {
          const Image16& image = frames[f].images[cam];
          std::copy(image.data(), image.data() + image.size(), views[cam].data);  // stride = width
        }
      }
      const double write_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - write_start).count();
      if (static_cast<int>(f) >= warmup) t.in_place_write.push_back(write_ms);
      obs =
          vk.process_in_place(frames[f].t_ns, frames[f].frame_index, as_pipeline && f > 0 ? &prediction : nullptr,
                              eight_bit ? frontend::vulkan::InputFormat::Gray8 : frontend::vulkan::InputFormat::Gray16);
    } else {
      obs = fe.process(frames[f], as_pipeline && f > 0 ? &prediction : nullptr);
    }
#else
    (void)in_place;
    (void)eight_bit;
    obs = fe.process(frames[f], as_pipeline && f > 0 ? &prediction : nullptr);
#endif
    if (f == 0) {
      t.first_wall = fe.last_times().total_ms;
#if VKVIO_WITH_VULKAN
      if (gpu) t.first_gpu_total = static_cast<frontend::vulkan::VulkanFrontend&>(fe).last_gpu_times().total_ms;
#endif
    }
    if (static_cast<int>(f) < warmup) continue;
    const FrontendStageTimes& s = fe.last_times();
    t.wall.push_back(s.total_ms);
    t.pyramid.push_back(s.pyramid_ms);
    t.tracking.push_back(s.tracking_ms);
    t.detection.push_back(s.detection_ms);
    t.matching.push_back(s.matching_ms);
    for (const auto& cam : obs.cams) points += static_cast<double>(cam.size());
#if VKVIO_WITH_VULKAN
    if (gpu) {
      const auto& g = static_cast<frontend::vulkan::VulkanFrontend&>(fe).last_gpu_times();
      t.gpu_total.push_back(g.total_ms);
      t.upload.push_back(g.upload_ms);
      t.readback.push_back(g.readback_ms);
      t.host_inputs.push_back(g.host_inputs_ms);
      t.host_record.push_back(g.host_record_ms);
      t.host_submit_wait.push_back(g.host_submit_wait_ms);
      t.host_results.push_back(g.host_results_ms);
      t.dispatches = g.dispatches;
      t.barriers = g.barriers;
      t.keep_warm_dispatches = static_cast<frontend::vulkan::VulkanFrontend&>(fe).keep_warm_dispatches();
      for (const auto& [name, ms] : frontend::vulkan::host_steps(g, s.total_ms)) t.host_steps[name].push_back(ms);
    }
#else
    (void)gpu;
#endif
  }
  t.points_per_frame = t.wall.empty() ? 0 : points / static_cast<double>(t.wall.size());
  return t;
}

nlohmann::json timings_json(const Timings& t) {
  nlohmann::json j = {{"frames", t.wall.size()},
                      {"points_per_frame", t.points_per_frame},
                      {"host_wall", to_json(stats_of(t.wall))},
                      {"pyramid", to_json(stats_of(t.pyramid))},
                      {"tracking", to_json(stats_of(t.tracking))},
                      {"detection", to_json(stats_of(t.detection))},
                      {"matching", to_json(stats_of(t.matching))}};
  if (!t.gpu_total.empty()) {
    j["gpu_total"] = to_json(stats_of(t.gpu_total));
    j["gpu_upload_copy"] = to_json(stats_of(t.upload));
    j["gpu_readback_copy"] = to_json(stats_of(t.readback));
    j["host_inputs"] = to_json(stats_of(t.host_inputs));
    j["host_record"] = to_json(stats_of(t.host_record));
    j["host_submit_wait"] = to_json(stats_of(t.host_submit_wait));
    j["host_results"] = to_json(stats_of(t.host_results));
    for (const auto& [name, series] : t.host_steps) j["host_steps"][name] = to_json(stats_of(series));
  }
  if (!t.in_place_write.empty()) j["in_place_image_write_not_in_wall"] = to_json(stats_of(t.in_place_write));
  const double p50 = stats_of(t.wall).p50;
  j["first_frame"] = {{"wall_ms", t.first_wall},
                      {"gpu_total_ms", t.first_gpu_total},
                      {"wall_over_p50", p50 > 0 ? t.first_wall / p50 : 0.0}};
  if (!t.gpu_total.empty()) {
    j["dispatches_per_frame"] = t.dispatches;
    j["barriers_per_frame"] = t.barriers;
    j["keep_warm_dispatches"] = t.keep_warm_dispatches;
  }
  return j;
}

}  // namespace vkvio::bench
