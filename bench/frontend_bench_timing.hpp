// SPDX-License-Identifier: BSD-3-Clause
// frontend_vulkan_bench's measurement: a frontend run over frames, per frame the host wall time, the
// stage times and (Vulkan) the GPU stage times from timestamps, and their statistics as JSON.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/frontend/frontend.hpp"

namespace vkvio::bench {

struct Stats {
  double mean = 0, std = 0, p50 = 0, p99 = 0, min = 0, max = 0;
};

Stats stats_of(std::vector<double> v);
nlohmann::json to_json(const Stats& s);

struct Timings {
  double first_wall = 0, first_gpu_total = 0;  ///< frame 0 (never in the measured frames)
  uint32_t dispatches = 0, barriers = 0;       ///< recorded per frame (the last frame's)
  uint64_t keep_warm_dispatches = 0;
  std::vector<double> wall, pyramid, tracking, detection, matching, gpu_total, upload, readback;
  std::vector<double> host_inputs, host_record, host_submit_wait, host_results;
  /// Vulkan: every host step of the frame (GpuStageTimes::host_*_ms, named without "host_"), and
  /// "without_wait": the frame's wall time less its fence wait (the host's own work).
  std::map<std::string, std::vector<double>> host_steps;
  std::vector<double> in_place_write;  ///< in-place mode: the untimed image write into upload memory
  double points_per_frame = 0;
};

/// Runs `fe` over `frames`; the first `warmup` frames are not measured. `gpu`: `fe` is a
/// VulkanFrontend, whose GPU times are read too.
/// `in_place` (Vulkan only): each frame's images are first written into the frontend's upload memory
/// (input_images(), what a decoder writing there would do; that write is timed apart, in
/// `in_place_write`, and is NOT in the frame's wall time), then process_in_place() runs the frame.
/// `eight_bit` (with in_place): the images are written as 8-bit pixels (input_images8), as an 8-bit
/// decoder would; only for sequences whose 16-bit pixels all have a zero low byte.
/// `pace_ms` > 0: that long idle (sleeping) after each frame, as between the frames of a real run.
/// `as_pipeline`: process() (or process_in_place()) called as the odometry calls it: the backend's depth
/// guess handed over before each frame (varying, as the backend's average depth does: the non-overlap
/// cells are recomputed) and the previous frame's keypoints given as the predicted positions.
Timings time_frames(frontend::Frontend& fe, const std::vector<FrameSet>& frames, int warmup, bool gpu,
                    bool in_place = false, bool eight_bit = false, double pace_ms = 0, bool as_pipeline = false);

/// The statistics of every series, the first frame and (Vulkan) the work recorded per frame.
nlohmann::json timings_json(const Timings& t);

}  // namespace vkvio::bench
